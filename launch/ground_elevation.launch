<launch>
  <!-- The ground robot's elevation map and geometric traversability (paper §III-A).
       Topics and services live in the robot's namespace (DESIGN.md §3):
         in:  <ns>/lidar/points (PointCloud2, remap with points:=), TF map_frame -> base_frame -> sensor
         out: <ns>/traversability_grid, <ns>/traversability_map, <ns>/elevation_cloud, /diagnostics
         srv: <ns>/query_footprint, <ns>/clear_map, <ns>/save_map, <ns>/load_map
       View it with: rviz -d $(find marsupial_explorer)/rviz/elevation.rviz -->
  <arg name="ns" default="ground"/>
  <arg name="map_frame" default="ground/odom"/>
  <arg name="base_frame" default="ground/base_link"/>
  <arg name="points" default="lidar/points"/>
  <arg name="params" default="$(find marsupial_explorer)/config/ground/elevation.yaml"/>
  <group ns="$(arg ns)">
    <node pkg="marsupial_explorer" type="elevation_mapping_node" name="elevation_mapping"
          output="screen">
      <rosparam command="load" file="$(arg params)"/>
      <!-- The map follows base_frame in map_frame (odom: continuous, never jumps). -->
      <param name="map_frame" value="$(arg map_frame)"/>
      <param name="base_frame" value="$(arg base_frame)"/>
      <!-- Husky base_link lies on the ground contact plane's projection (REP-105 base_footprint
           coincides): the height band is centred on it. -->
      <param name="base_to_ground_m" value="0.0"/>
      <!-- A 10 Hz LiDAR: wait up to 2 scan periods for odometry TF before dropping a cloud. -->
      <param name="transform_tolerance_s" value="0.2"/>
      <!-- 5 clouds = 0.5 s of scans: more waiting would only feed stale data to the planner. -->
      <param name="queue_size" value="5"/>
      <!-- 2 Hz maps for the planner (which mirrors traversability_grid) and rviz. -->
      <param name="publish_rate_hz" value="2.0"/>
      <!-- 1 Hz diagnostics, the diagnostic_aggregator convention. -->
      <param name="diagnostics_rate_hz" value="1.0"/>
      <remap from="lidar/points" to="$(arg points)"/>
    </node>
  </group>
</launch>
