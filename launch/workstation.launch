<launch>
  <!-- The vision and control side of the pipeline: the feature extractor, the fuzzy estimator and
       the servo controller, loaded into a manager or, with none, each standalone. Beside
       sim.launch (or a real camera and robot driver) on another machine of the same ROS master,
       this is the workstation of the README's multi-machine recipe; pipeline.launch is both on one
       machine. camera/image_raw -> features -> estimate -> camera_motion. Under a simulator, start
       it once /use_sim_time is set. -->
  <arg name="manager" default="" doc="name of the nodelet manager to load into; empty: one process per component"/>
  <arg name="bond" default="true" doc="false in rostests: Debian's nodelet aborts at teardown with bond"/>
  <arg name="rules_dir" default="$(find fuzzy_visual_servo)/config/rules" doc="folder of the estimator's tables"/>
  <arg name="learned_dir" default="$(arg rules_dir)" doc="folder of fmfnn.yaml and trajectories.yaml"/>
  <arg name="law" default="predictive" doc="control law, config/law_LAW.yaml: paper or predictive"/>
  <arg name="image" default="camera/image_raw" doc="the FeatureExtractor's image topic (e.g. camera/image_rect of image_proc); its camera_info is the one beside it"/>
  <arg name="pitch_and_roll_actuated" default="false" doc="true where the robot executes pitch and roll (the free camera)"/>
  <arg name="ns" default="" doc="namespace to start everything of this file in, relative to the one it is started or included in (empty: that one), e.g. ns:=robot1"/>

  <!-- With ns: this file again inside that namespace, ns cleared (roslaunch refuses an empty one). -->
  <group if="$(eval arg('ns') != '')" ns="$(eval arg('ns') or 'unused')">
    <include file="$(dirname)/workstation.launch" pass_all_args="true"><arg name="ns" value=""/></include>
  </group>
  <group unless="$(eval arg('ns') != '')">
    <include file="$(find fuzzy_visual_servo)/launch/feature_extractor.launch">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="bond" value="$(arg bond)"/>
      <arg name="rules_dir" value="$(arg rules_dir)"/>
      <arg name="image" value="$(arg image)"/>
    </include>
    <include file="$(find fuzzy_visual_servo)/launch/fuzzy_estimator.launch">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="bond" value="$(arg bond)"/>
      <arg name="rules_dir" value="$(arg rules_dir)"/>
    </include>
    <include file="$(find fuzzy_visual_servo)/launch/servo_controller.launch">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="bond" value="$(arg bond)"/>
      <arg name="fmfnn_file" value="$(arg learned_dir)/fmfnn.yaml"/>
      <arg name="trajectory_library_file" value="$(arg learned_dir)/trajectories.yaml"/>
      <arg name="range_table" value="$(arg rules_dir)/range.yaml"/>
      <arg name="law" value="$(arg law)"/>
      <arg name="pitch_and_roll_actuated" value="$(arg pitch_and_roll_actuated)"/>
    </include>
  </group>
</launch>
