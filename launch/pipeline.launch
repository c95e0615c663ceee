<launch>
  <!-- The servo pipeline loaded into an existing nodelet manager (run it with /use_sim_time
       true), or, with no manager, each component standalone in its own process (sim.launch sets
       /use_sim_time then): the simulated SCARA and camera, the feature extractor, the fuzzy
       estimator and the servo controller. camera/image_raw -> features -> estimate ->
       camera_motion -> ScaraSim. -->
  <arg name="manager" default="" doc="name of the nodelet manager to load into; empty: one process per component"/>
  <arg name="bond" default="true" doc="false in rostests: Debian's nodelet aborts at teardown with bond"/>
  <arg name="rules_dir" default="$(find fuzzy_visual_servo)/config/rules" doc="folder of the estimator's tables"/>
  <arg name="learned_dir" default="$(arg rules_dir)" doc="folder of fmfnn.yaml and trajectories.yaml"/>
  <arg name="robot" default="scara"
       doc="scara (the paper's; config/scenario_paper.yaml) or free_camera (six DOF; config/scenario_free_camera.yaml): must match the scenario's robot.kind"/>
  <arg name="scenario" default="$(eval find('fuzzy_visual_servo') + ('/config/scenario_free_camera.yaml' if arg('robot') == 'free_camera' else '/config/scenario_paper.yaml'))"/>
  <arg name="urdf" default="$(find fuzzy_visual_servo)/urdf/scara.urdf"/>
  <arg name="real_time_factor" default="0.0" doc="simulated seconds per wall second; 0 = as fast as possible"/>
  <arg name="start_paused" default="false" doc="true: the simulation waits for unpause_physics"/>
  <arg name="law" default="predictive" doc="control law, config/law_LAW.yaml: paper or predictive"/>
  <arg name="image" default="camera/image_raw" doc="the FeatureExtractor's image topic (e.g. camera/image_rect of image_proc); its camera_info is the one beside it"/>
  <arg name="ns" default="" doc="namespace to start everything of this file in, relative to the one it is started or included in (empty: that one), e.g. ns:=robot1"/>

  <!-- With ns: this file again inside that namespace, ns cleared (roslaunch refuses an empty one). -->
  <group if="$(eval arg('ns') != '')" ns="$(eval arg('ns') or 'unused')">
    <include file="$(dirname)/pipeline.launch" pass_all_args="true"><arg name="ns" value=""/></include>
  </group>
  <group unless="$(eval arg('ns') != '')">
    <include file="$(find fuzzy_visual_servo)/launch/sim.launch">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="bond" value="$(arg bond)"/>
      <arg name="robot" value="$(arg robot)"/>
      <arg name="scenario" value="$(arg scenario)"/>
      <arg name="urdf" value="$(arg urdf)"/>
      <arg name="real_time_factor" value="$(arg real_time_factor)"/>
      <arg name="start_paused" value="$(arg start_paused)"/>
    </include>
    <include file="$(find fuzzy_visual_servo)/launch/workstation.launch">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="bond" value="$(arg bond)"/>
      <arg name="rules_dir" value="$(arg rules_dir)"/>
      <arg name="learned_dir" value="$(arg learned_dir)"/>
      <arg name="law" value="$(arg law)"/>
      <arg name="pitch_and_roll_actuated" value="$(eval arg('robot') == 'free_camera')"/>
      <arg name="image" value="$(arg image)"/>
    </include>
  </group>
</launch>
