<launch>
  <!-- The integrated ground-aerial mission in simulation (docs/mission_sim_node.md):
       mission_sim_node simulates the Husky and the drone in a world of config/worlds/ and publishes
       /clock, their sensors, odometry and TF; ground.launch and aerial.launch run both robots'
       whole pipelines on simulated time. The drone rides on the Husky until its graph_handoff_node
       accepts a handoff, then flies its own planner's way points.
         roslaunch marsupial_explorer sim_mission.launch world:=stairs_gallery seed:=7
       Args:
         world        stairs_gallery  a name of config/worlds/ or a world YAML path
         seed         7       sensor noise seed
         rate         1.0     target real-time factor (slower when the CPU cannot keep up)
         endurance_s  480     the drone's flight time budget [s]
         duration_s   0       simulated seconds after which the mission ends (0 = never)
         segmenter    onnx    the shipped network (models/), as on a robot; label_image: the
                              simulator's ground-truth classes (/ground_truth/class_image)
         rviz         false   rviz with rviz/mission.rviz
         record_bag   ""      a bag path: record the mission (poses, commands, graphs, status)
         record_sensors false  also record the LiDAR clouds and camera images (large)
         record_views false  also record what rviz/mission.rviz shows (both robots' graphs
                              markers and occupied voxels), for scripts/rviz_snapshot
         ground_tsdf_range_m 12  the ground TSDF's integration range in the mission (the shipped
                              20 m makes a straight tunnel inside the 20 m local box look fully
                              explored from the start: docs/mission_sim_node.md)
         report_dir   ""      a directory: run mission_evaluator_node, which writes report.md,
                              metrics.json and PNGs there at duration_s (and then ends the launch)
         exit_on_end  true    false: the evaluator stays up after writing the report (rostest)
  -->
  <arg name="world" default="stairs_gallery"/>
  <arg name="seed" default="7"/>
  <arg name="rate" default="1.0"/>
  <arg name="endurance_s" default="480.0"/>
  <arg name="duration_s" default="0.0"/>
  <arg name="segmenter" default="onnx"/>
  <arg name="rviz" default="false"/>
  <arg name="record_bag" default=""/>
  <arg name="record_sensors" default="false"/>
  <arg name="record_views" default="false"/>
  <arg name="report_dir" default=""/>
  <arg name="exit_on_end" default="true"/>
  <arg name="ground_tsdf_range_m" default="12.0"/>

  <param name="use_sim_time" value="true"/>

  <node pkg="marsupial_explorer" type="mission_sim_node" name="mission_sim" output="screen"
        required="true">
    <rosparam command="load" file="$(find marsupial_explorer)/config/mission/mission_sim.yaml"/>
    <param name="world" value="$(arg world)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="rate" value="$(arg rate)"/>
    <param name="duration_s" value="$(arg duration_s)"/>
    <param name="aerial/endurance_s" value="$(arg endurance_s)"/>
  </node>

  <include file="$(find marsupial_explorer)/launch/ground.launch">
    <arg name="use_sim_time" value="true"/>
    <arg name="segmenter" value="$(arg segmenter)"/>
    <arg name="labels" value="/ground_truth/class_image"/>
  </include>
  <param name="/ground/trav_tsdf/max_range_m" value="$(arg ground_tsdf_range_m)"/>
  <include file="$(find marsupial_explorer)/launch/aerial.launch">
    <arg name="use_sim_time" value="true"/>
  </include>
  <!-- Nobody co-localizes the robots in simulation: the handoff uses the true map -> aerial/odom
       that mission_sim_node also broadcasts (aerial/odom_in_map in config/mission/mission_sim.yaml). -->
  <rosparam param="/aerial/graph_handoff/T_map_aerialodom">[0.0, 0.0, 0.0, 0.0]</rosparam>
  <param name="/aerial/graph_handoff/publish_tf" value="false"/>

  <node if="$(eval report_dir != '')" pkg="marsupial_explorer" type="mission_evaluator_node"
        name="mission_evaluator" output="screen" required="$(arg exit_on_end)">
    <param name="world" value="$(arg world)"/>
    <param name="report_dir" value="$(arg report_dir)"/>
    <param name="mission_duration_s" value="$(arg duration_s)"/>
    <param name="exit_on_end" value="$(arg exit_on_end)"/>
    <!-- the simulated LiDARs' fans are mission_sim's (docs/mission_evaluator.md) -->
    <param name="sim_node" value="/mission_sim"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="mission_rviz"
        args="-d $(find marsupial_explorer)/rviz/mission.rviz"/>

  <arg name="mission_topics" value="/clock /tf /tf_static /mission_sim/status /ground/odom
       /aerial/odom /ground_truth/pose /ground_truth/aerial_pose /ground/planned_path
       /ground/way_point /aerial/planned_path /aerial/way_point /ground/status /aerial/status
       /ground/deployment_zone /aerial/deployment_zone /aerial/unified_graph /ground/handoff_log
       /aerial/handoff_log /ground/local_graph /ground/candidate_graph /aerial/local_graph /ground/tsdf_blocks
       /diagnostics"/>
  <arg name="sensor_topics" value="/ground/lidar/points /ground/camera/color/image_raw
       /ground/camera/color/camera_info /ground/camera/aligned_depth_to_color/image_raw
       /ground/camera/aligned_depth_to_color/camera_info /ground_truth/class_image
       /aerial/lidar/points"/>
  <arg name="view_topics" value="/ground/graphs /aerial/graphs /ground/occupied_voxels
       /aerial/occupied_voxels /ground/elevation_cloud"/>
  <arg name="sensor_part" value="$(eval sensor_topics if record_sensors else '')"/>
  <arg name="view_part" value="$(eval view_topics if record_views else '')"/>
  <node if="$(eval record_bag != '')" pkg="rosbag" type="record" name="mission_record"
        args="--lz4 -O $(arg record_bag) $(arg mission_topics) $(arg sensor_part) $(arg view_part)"/>
</launch>
