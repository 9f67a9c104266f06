<launch>
  <!-- The aerial robot's computer (the drone): TSDF from its plain LiDAR (use_traversability
       false), graph_handoff_node (co-localization + the HandoffGraph service) and the graph
       planner in mode aerial, all in namespace /aerial (DESIGN.md §3), with config/aerial/*.yaml.
       Multi-machine use: docs/multi_machine.md.

       Frames: aerial/odom (the drone's odometry; its maps, graphs and paths live in it)
               -> aerial/base_link -> aerial/lidar. map -> aerial/odom is the static transform
               graph_handoff_node broadcasts after a successful co-localization (DESIGN.md §5.5).
       In (relative to /aerial): lidar/points (sensor_msgs/PointCloud2, x y z), TF.
       Out: tsdf_blocks, unified_graph, deployment_zone (latched), handoff_log, planned_path,
               way_point, graphs, local_graph, candidate_graph, candidate_paths, status,
               /diagnostics.
       Serves: /aerial/colocalize, /aerial/handoff_graph (what the ground robot calls: the only
               traffic of the mission that must cross the link).

       Args (stable: sim_mission.launch includes this file with them):
         use_sim_time  false   true when a bag or a simulator publishes /clock
         machine       aerial  name of the <machine> every node of this file runs on
         address       localhost  its host name or IP (the drone computer, as the master sees it)
         env_loader    ""      remote hosts only: the env-loader script on that host, e.g. the
                               workspace's devel/env.sh (roslaunch starts nodes there over ssh)
         rviz          false   start rviz with rviz/aerial.rviz (on this machine)
         points        lidar/points  the drone's LiDAR topic (relative to /aerial)
         tsdf_autosave_period_s  60  the TSDF is saved this often (wall s, 0 = off) to a file of
                               this launch and reloaded when trav_tsdf_node respawns after a crash
  -->
  <arg name="use_sim_time" default="false"/>
  <arg name="machine" default="aerial"/>
  <arg name="address" default="localhost"/>
  <arg name="env_loader" default=""/>
  <arg name="rviz" default="false"/>
  <arg name="points" default="lidar/points"/>
  <arg name="tsdf_autosave_period_s" default="60.0"/>

  <param name="use_sim_time" value="$(arg use_sim_time)"/>
  <!-- env-loader only when given: roslaunch needs none for a local machine. -->
  <machine name="$(arg machine)" address="$(arg address)" env-loader="$(arg env_loader)"
           if="$(eval env_loader != '')"/>
  <machine name="$(arg machine)" address="$(arg address)" unless="$(eval env_loader != '')"/>

  <group ns="aerial">
    <!-- A crashed TSDF restarts and reloads its last autosave. The handoff stays required: a
         restart would lose the co-localization and the answered handoff ids. -->
    <node machine="$(arg machine)" pkg="marsupial_explorer" type="trav_tsdf_node"
          name="trav_tsdf" output="screen" respawn="true" respawn_delay="1">
      <rosparam command="load" file="$(find marsupial_explorer)/config/aerial/tsdf.yaml"/>
      <param name="autosave_period_s" value="$(arg tsdf_autosave_period_s)"/>
      <param name="autosave_path" value="$(optenv ROS_HOME /tmp)/$(anon aerial_trav_tsdf).tsdf"/>
      <remap from="lidar/points" to="$(arg points)"/>
    </node>

    <node machine="$(arg machine)" pkg="marsupial_explorer" type="graph_handoff_node"
          name="graph_handoff" output="screen" required="true">
      <rosparam command="load" file="$(find marsupial_explorer)/config/aerial/handoff.yaml"/>
      <remap from="points" to="$(arg points)"/>
    </node>

    <node machine="$(arg machine)" pkg="marsupial_explorer" type="graph_planner_node"
          name="graph_planner" output="screen">
      <rosparam command="load" file="$(find marsupial_explorer)/config/aerial/planner.yaml"/>
    </node>

    <node if="$(arg rviz)" machine="$(arg machine)" pkg="rviz" type="rviz" name="rviz"
          args="-d $(find marsupial_explorer)/rviz/aerial.rviz"/>
  </group>
</launch>
