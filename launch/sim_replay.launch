<launch>
  <!-- Plays a bag written by make_bag (docs/sim.md) on simulated time. View it with
       rviz -d $(rospack find marsupial_explorer)/rviz/sim.rviz (rviz is not a package dependency
       yet, so this file does not start it). Example:
       roslaunch marsupial_explorer sim_replay.launch bag:=/tmp/run.bag rate:=0.5 -->
  <arg name="bag" default="/tmp/run.bag" doc="bag written by make_bag"/>
  <arg name="rate" default="1.0" doc="playback speed factor"/>
  <arg name="loop" default="false" doc="play the bag in a loop"/>
  <param name="use_sim_time" value="true"/>
  <node pkg="rosbag" type="play" name="sim_bag_play" required="true"
        args="--clock --rate $(arg rate) $(arg bag)" unless="$(arg loop)"/>
  <node pkg="rosbag" type="play" name="sim_bag_play" required="true"
        args="--clock --loop --rate $(arg rate) $(arg bag)" if="$(arg loop)"/>
</launch>
