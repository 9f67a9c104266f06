<launch>
  <!-- The traversability-augmented TSDF (paper §III-B, docs/trav_tsdf_node.md).
       Topics and services live in the robot's namespace (DESIGN.md §3):
         in:  <ns>/points_traversability (use_traversability: true) or <ns>/lidar/points, TF
              world_frame <- sensor_frame
         out: <ns>/tsdf_blocks, <ns>/occupied_voxels, <ns>/mesh, /diagnostics
         srv: <ns>/save_map, <ns>/load_map, <ns>/clear_map, <ns>/export_octomap
       Aerial robot, plain LiDAR: ns:=aerial sensor_frame:=aerial/lidar use_traversability:=false -->
  <arg name="ns" default="ground"/>
  <arg name="params" default="$(find marsupial_explorer)/config/ground/tsdf.yaml"/>
  <arg name="sensor_frame" default="$(arg ns)/lidar"/>
  <arg name="use_traversability" default="true"/>
  <group ns="$(arg ns)">
    <node pkg="marsupial_explorer" type="trav_tsdf_node" name="trav_tsdf" output="screen">
      <rosparam command="load" file="$(arg params)"/>
      <param name="sensor_frame" value="$(arg sensor_frame)"/>
      <param name="use_traversability" value="$(arg use_traversability)"/>
    </node>
  </group>
</launch>
