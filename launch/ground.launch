<launch>
  <!-- The ground robot's computer (Clearpath Husky): elevation map, semantic fusion,
       traversability-augmented TSDF and the graph planner in mode ground, all in namespace
       /ground (DESIGN.md §3), with config/ground/*.yaml. Multi-machine use: docs/multi_machine.md.

       Frames: map (the ground robot's world frame; the maps, graphs and paths live in it)
               -> ground/odom -> ground/base_link -> ground/lidar, ground/camera_color_optical_frame
       In (relative to /ground): lidar/points, camera/color/image_raw,
               camera/aligned_depth_to_color/image_raw, camera/color/camera_info (the RealSense
               driver's names, also what make_bag writes), TF.
       Out: traversability_grid, points_traversability, tsdf_blocks, planned_path, way_point,
               graphs, local_graph, candidate_graph, candidate_paths, deployment_zone, status,
               handoff_log, /diagnostics.
       Calls: /aerial/handoff_graph (the handoff; config/ground/planner.yaml handoff/service).

       Args (stable: sim_mission.launch includes this file with them):
         use_sim_time  false   true when a bag or a simulator publishes /clock
         machine       ground  name of the <machine> every node of this file runs on
         address       localhost  its host name or IP (the Husky computer, as the master sees it)
         env_loader    ""      remote hosts only: the env-loader script on that host, e.g. the
                               workspace's devel/env.sh (roslaunch starts nodes there over ssh)
         rviz          false   start rviz with rviz/ground.rviz (on this machine)
         map_frame     map     world frame of every ground map and graph
         segmenter     onnx    onnx (the shipped network, models/) or label_image
         labels        camera/labels/image_raw  label_image only: the label topic (make_bag's
                               ground truth: /ground_truth/class_image)
         handoff_service  /aerial/handoff_graph   the aerial robot's HandoffGraph service
         tsdf_autosave_period_s  60  the TSDF is saved this often (wall s, 0 = off) to a file of
                               this launch and reloaded when trav_tsdf_node respawns after a crash
  -->
  <arg name="use_sim_time" default="false"/>
  <arg name="machine" default="ground"/>
  <arg name="address" default="localhost"/>
  <arg name="env_loader" default=""/>
  <arg name="rviz" default="false"/>
  <arg name="map_frame" default="map"/>
  <arg name="segmenter" default="onnx"/>
  <arg name="labels" default="camera/labels/image_raw"/>
  <arg name="handoff_service" default="/aerial/handoff_graph"/>
  <arg name="tsdf_autosave_period_s" default="60.0"/>

  <param name="use_sim_time" value="$(arg use_sim_time)"/>
  <!-- env-loader only when given: roslaunch needs none for a local machine. -->
  <machine name="$(arg machine)" address="$(arg address)" env-loader="$(arg env_loader)"
           if="$(eval env_loader != '')"/>
  <machine name="$(arg machine)" address="$(arg address)" unless="$(eval env_loader != '')"/>

  <group ns="ground">
    <node machine="$(arg machine)" pkg="marsupial_explorer" type="elevation_mapping_node"
          name="elevation_mapping" output="screen">
      <rosparam command="load" file="$(find marsupial_explorer)/config/ground/elevation.yaml"/>
      <!-- The planner reads the grid in its own world frame: the elevation map lives in map. -->
      <param name="map_frame" value="$(arg map_frame)"/>
      <param name="base_frame" value="ground/base_link"/>
      <param name="base_to_ground_m" value="0.0"/>
      <param name="transform_tolerance_s" value="0.2"/>
      <param name="publish_rate_hz" value="2.0"/>
    </node>

    <node machine="$(arg machine)" pkg="marsupial_explorer" type="semantic_fusion_node"
          name="semantic_fusion" output="screen">
      <rosparam command="load" file="$(find marsupial_explorer)/config/ground/semantics.yaml"/>
      <param name="segmenter" value="$(arg segmenter)"/>
      <param name="segmenter_config"
             value="$(find marsupial_explorer)/models/terrain_segmenter.yaml"/>
      <param name="label_map" value="$(find marsupial_explorer)/config/ground/label_map.yaml"/>
      <param name="world_frame" value="$(arg map_frame)"/>
      <remap from="color/image_raw" to="camera/color/image_raw"/>
      <remap from="color/camera_info" to="camera/color/camera_info"/>
      <remap from="depth/image_raw" to="camera/aligned_depth_to_color/image_raw"/>
      <remap from="labels/image_raw" to="$(arg labels)"/>
    </node>

    <!-- A crashed TSDF restarts and reloads its last autosave (at most one period of mapping
         lost); the planner's mirror gets the full map again. -->
    <node machine="$(arg machine)" pkg="marsupial_explorer" type="trav_tsdf_node"
          name="trav_tsdf" output="screen" respawn="true" respawn_delay="1">
      <rosparam command="load" file="$(find marsupial_explorer)/config/ground/tsdf.yaml"/>
      <param name="autosave_period_s" value="$(arg tsdf_autosave_period_s)"/>
      <param name="autosave_path" value="$(optenv ROS_HOME /tmp)/$(anon ground_trav_tsdf).tsdf"/>
      <param name="world_frame" value="$(arg map_frame)"/>
      <param name="sensor_frame" value="ground/lidar"/>
      <param name="use_traversability" value="true"/>
      <!-- The LiDAR never sees the ground within ~1.7 m of the Husky: unknown voxels in a 1.5 m
           cylinder above the base count as free (observed ones stay as seen; unknown_clearing.h).
           Up to 1.2 m: the planner's 0.45 m body capsule at 0.6 m reaches 1.05 m. -->
      <param name="base_frame" value="ground/base_link"/>
      <param name="clear_unknown/radius_m" value="1.5"/>
      <param name="clear_unknown/z_min_m" value="0.1"/>
      <param name="clear_unknown/z_max_m" value="1.2"/>
    </node>

    <node machine="$(arg machine)" pkg="marsupial_explorer" type="graph_planner_node"
          name="graph_planner" output="screen">
      <rosparam command="load" file="$(find marsupial_explorer)/config/ground/planner.yaml"/>
      <param name="mode" value="ground"/>
      <param name="map_frame" value="$(arg map_frame)"/>
      <param name="base_frame" value="ground/base_link"/>
      <param name="handoff/service" value="$(arg handoff_service)"/>
    </node>

    <node if="$(arg rviz)" machine="$(arg machine)" pkg="rviz" type="rviz" name="rviz"
          args="-d $(find marsupial_explorer)/rviz/ground.rviz"/>
  </group>
</launch>
