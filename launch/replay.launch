<launch>
  <!-- The ground pipeline (launch/ground.launch: elevation, semantic fusion, TSDF, planner in
       namespace /ground) over a recorded bag, on the bag's time. The bag needs the topics and
       frames ground.launch reads (/ground/lidar/points, /ground/camera/..., /tf, /tf_static), as
       make_bag writes them; remap at record time or with rosbag play's topic remapping otherwise.

         roslaunch marsupial_explorer replay.launch bag:=/path/run.bag [rate:=0.5] [rviz:=true]

       Args:
         bag        (required) the recorded bag
         rate       1.0    playback speed factor (lower it when the pipeline cannot keep up)
         start      0      seconds into the bag to start from
         rviz       false  start rviz with rviz/ground.rviz
         segmenter  onnx   onnx (the shipped network) or label_image (a label topic in the bag)
         labels     /ground_truth/class_image   label_image only: the label topic
         record     ""     if set, record the pipeline's outputs to this bag path
  -->
  <arg name="bag" default="" doc="the recorded bag (required: rosbag play refuses to start without it)"/>
  <arg name="rate" default="1.0"/>
  <arg name="start" default="0"/>
  <arg name="rviz" default="false"/>
  <arg name="segmenter" default="onnx"/>
  <arg name="labels" default="/ground_truth/class_image"/>
  <arg name="record" default=""/>

  <include file="$(find marsupial_explorer)/launch/ground.launch">
    <arg name="use_sim_time" value="true"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="segmenter" value="$(arg segmenter)"/>
    <arg name="labels" value="$(arg labels)"/>
  </include>

  <!-- Players start a moment after the nodes so no early scan is lost. -->
  <node pkg="rosbag" type="play" name="replay_play" required="true"
        args="--clock --delay 3 --rate $(arg rate) --start $(arg start) $(arg bag)"/>
  <node if="$(eval record != '')" pkg="rosbag" type="record" name="replay_record"
        args="-O $(arg record) /tf /tf_static /ground/traversability_grid /ground/planned_path
              /ground/way_point /ground/graphs /ground/candidate_graph /ground/deployment_zone
              /ground/status /ground/handoff_log /ground/occupied_voxels /diagnostics"/>
</launch>
