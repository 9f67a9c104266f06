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
  <!-- Respawned after a crash, the node reloads its last autosave (0: no autosave). -->
  <arg name="autosave_period_s" default="0.0"/>
  <arg name="autosave_path" default="$(optenv ROS_HOME /tmp)/$(anon trav_tsdf).tsdf"/>
  <group ns="$(arg ns)">
    <node pkg="marsupial_explorer" type="trav_tsdf_node" name="trav_tsdf" output="screen"
          respawn="true" respawn_delay="1">
      <rosparam command="load" file="$(arg params)"/>
      <param name="sensor_frame" value="$(arg sensor_frame)"/>
      <param name="use_traversability" value="$(arg use_traversability)"/>
      <param name="autosave_period_s" value="$(arg autosave_period_s)"/>
      <param name="autosave_path" value="$(arg autosave_path)"/>
    </node>
  </group>
</launch>
