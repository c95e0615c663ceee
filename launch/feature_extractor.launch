<launch>
  <!-- Loads the FeatureExtractor nodelet into an existing manager, or runs it standalone when no
       manager is given.
       image + its camera_info (image_transport's CameraSubscriber: the camera_info beside the image,
       e.g. camera/camera_info for camera/image_raw) -> features, features/debug_image -->
  <arg name="manager" default="" doc="name of the nodelet manager to load into; empty: a standalone nodelet in its own process"/>
  <arg name="bond" default="true" doc="false in rostests: Debian's nodelet aborts at teardown with bond"/>
  <arg name="camera" default="camera" doc="namespace of image_raw and camera_info (the default image)"/>
  <arg name="image" default="$(arg camera)/image_raw"
       doc="the image topic, e.g. camera/image_rect of image_proc; its camera_info is the one beside it"/>
  <arg name="image_is_rectified" default="false"
       doc="true: the image is rectified (the features with camera_info's P); a topic named image_rect* is taken as rectified anyway"/>
  <arg name="params" default="$(find fuzzy_visual_servo)/config/feature_extractor.yaml"/>
  <arg name="rules_dir" default="$(find fuzzy_visual_servo)/config/rules"
       doc="folder of the estimator's range.yaml: the camera the tables were calibrated with, in whose pixels the features are measured"/>
  <arg name="bond_flag" value="$(eval '' if str(arg('bond')).lower() == 'true' else '--no-bond')"/>
  <arg name="command" value="$(eval 'standalone' if arg('manager') == '' else 'load')"/>
  <arg name="ns" default="" doc="namespace to start everything of this file in, relative to the one it is started or included in (empty: that one), e.g. ns:=robot1"/>

  <!-- With ns: this file again inside that namespace, ns cleared (roslaunch refuses an empty one). -->
  <group if="$(eval arg('ns') != '')" ns="$(eval arg('ns') or 'unused')">
    <include file="$(dirname)/feature_extractor.launch" pass_all_args="true"><arg name="ns" value=""/></include>
  </group>
  <group unless="$(eval arg('ns') != '')">
    <node pkg="nodelet" type="nodelet" name="feature_extractor"
          args="$(arg command) fuzzy_visual_servo/FeatureExtractor $(arg manager) $(arg bond_flag)">
      <rosparam command="load" file="$(arg params)"/>
      <param name="range_table" value="$(arg rules_dir)/range.yaml"/>
      <param name="image_is_rectified" value="$(arg image_is_rectified)"/>
      <remap from="image" to="$(arg image)"/>
    </node>
  </group>
</launch>
