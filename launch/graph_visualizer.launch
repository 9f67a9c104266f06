<launch>
  <!-- Shows a NavigationGraph topic in rviz as markers. Remap `graph` to the graph to watch, e.g.
       roslaunch marsupial_explorer graph_visualizer.launch graph:=/ground/candidate_graph -->
  <arg name="graph" default="graph"/>
  <arg name="markers" default="graph_markers"/>
  <arg name="config" default="$(find marsupial_explorer)/config/graph_visualizer.yaml"/>
  <node pkg="marsupial_explorer" type="graph_visualizer_node" name="graph_visualizer" output="screen">
    <remap from="graph" to="$(arg graph)"/>
    <remap from="graph_markers" to="$(arg markers)"/>
    <rosparam command="load" file="$(arg config)"/>
  </node>
</launch>
