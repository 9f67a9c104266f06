<launch>
  <!-- The hierarchical graph planner (paper §III-C). mode:=aerial on the drone. -->
  <arg name="ns" default="ground"/>
  <arg name="config" default="$(find marsupial_explorer)/config/ground/planner.yaml"/>
  <arg name="mode" default="ground"/>
  <group ns="$(arg ns)">
    <node name="graph_planner" pkg="marsupial_explorer" type="graph_planner_node" output="screen"
          required="false">
      <rosparam command="load" file="$(arg config)"/>
      <param name="mode" value="$(arg mode)"/>
    </node>
  </group>
</launch>
