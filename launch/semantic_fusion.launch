<launch>
  <!-- semantic_fusion_node of the ground robot: colour/labels + aligned depth + LiDAR → T^s cloud.
       Remap the camera and LiDAR topics to your drivers'. -->
  <arg name="ns" default="ground"/>
  <arg name="segmenter" default="label_image"/>
  <arg name="segmenter_config" default=""/>
  <arg name="label_map" default="$(find marsupial_explorer)/config/ground/label_map.yaml"/>
  <arg name="world_frame" default="map"/>
  <group ns="$(arg ns)">
    <node pkg="marsupial_explorer" type="semantic_fusion_node" name="semantic_fusion" output="screen">
      <rosparam command="load" file="$(find marsupial_explorer)/config/ground/semantics.yaml"/>
      <param name="segmenter" value="$(arg segmenter)"/>
      <param name="segmenter_config" value="$(arg segmenter_config)"/>
      <param name="label_map" value="$(arg label_map)"/>
      <param name="world_frame" value="$(arg world_frame)"/>
    </node>
  </group>
</launch>
