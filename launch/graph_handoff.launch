<launch>
  <!-- Aerial side of the ground-to-aerial handoff: serves `colocalize` and `handoff_graph`,
       publishes `unified_graph`, `deployment_zone` (latched) and `handoff_log`. Include it inside
       the aerial robot's namespace (e.g. <group ns="aerial">). -->
  <arg name="config" default="$(find marsupial_explorer)/config/aerial/handoff.yaml"/>
  <arg name="points" default="lidar/points"/>
  <node pkg="marsupial_explorer" type="graph_handoff_node" name="graph_handoff" output="screen"
        required="true">
    <rosparam command="load" file="$(arg config)"/>
    <remap from="points" to="$(arg points)"/>
  </node>
</launch>
