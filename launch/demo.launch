<launch>
  <!-- The whole pipeline in one nodelet manager (split:=true: one process per component) under
       simulated time: the simulated SCARA, the
       feature extractor, the fuzzy estimator and the servo controller with the shipped learned
       tables, and the rviz markers. demo_supervisor servos from A1..A4 in turn, prints a summary
       table and exits (0 iff every start arrived), which ends the launch (rviz:=false). -->
  <arg name="rviz" default="false" doc="true: open rviz (rviz/fuzzy_visual_servo.rviz), run at real time, stay open until rviz is closed"/>
  <arg name="real_time_factor" default="$(eval 1.0 if str(arg('rviz')).lower() == 'true' else 0.0)"
       doc="simulated seconds per wall second; 0 = as fast as possible (default 1 with rviz, else 0)"/>
  <arg name="bond" default="false" doc="the manager lives and dies with this launch, so no bond is needed"/>
  <arg name="rules_dir" default="$(find fuzzy_visual_servo)/config/rules"
       doc="folder of the estimator's tables and the learned fmfnn.yaml, trajectories.yaml"/>
  <arg name="learned_dir" default="$(arg rules_dir)" doc="folder of fmfnn.yaml and trajectories.yaml"/>
  <arg name="robot" default="scara"
       doc="scara (the paper's; config/scenario_paper.yaml) or free_camera (six DOF; config/scenario_free_camera.yaml): must match the scenario's robot.kind"/>
  <arg name="scenario" default="$(eval find('fuzzy_visual_servo') + ('/config/scenario_free_camera.yaml' if arg('robot') == 'free_camera' else '/config/scenario_paper.yaml'))"/>
  <arg name="law" default="predictive"
       doc="control law of the servo controller, config/law_LAW.yaml: paper or predictive"/>
  <arg name="image" default="camera/image_raw" doc="the FeatureExtractor's image topic (e.g. camera/image_rect of image_proc); its camera_info is the one beside it"/>
  <arg name="start_count" default="4" doc="servo from the first this many test starts A_i"/>
  <arg name="summary_file" default="" doc="also write the summary table here (make demo reads its verdict)"/>
  <arg name="record" default="" doc="also record the runs into this bag with record.launch (absolute path): what retrain needs"/>
  <arg name="record_extra_topics" default="" doc="more topics to record, e.g. features/debug_image to see the overlay when playing the bag into rviz"/>
  <arg name="start_delay" default="$(eval 2.0 if str(arg('record')) != '' else 0.0)"
       doc="[s] of wall time before the simulation starts: for a recorder to connect first (default 2 with record, else 0)"/>
  <arg name="end_launch" default="$(eval str(arg('rviz')).lower() != 'true')"
       doc="the supervisor ends the launch when it has servoed from every start, as Ctrl-C would (default: unless rviz is open)"/>
  <arg name="split" default="false"
       doc="true: each component (simulator, extractor, estimator, controller, markers) in its own process, no shared manager"/>
  <arg name="manager" value="$(eval '' if str(arg('split')).lower() == 'true' else 'fvs_manager')"/>
  <arg name="ns" default="" doc="namespace to start everything of this file in, relative to the one it is started or included in (empty: that one), e.g. ns:=robot1"/>

  <!-- With ns: this file again inside that namespace, ns cleared (roslaunch refuses an empty one). -->
  <group if="$(eval arg('ns') != '')" ns="$(eval arg('ns') or 'unused')">
    <include file="$(dirname)/demo.launch" pass_all_args="true"><arg name="ns" value=""/></include>
  </group>
  <group unless="$(eval arg('ns') != '')">
    <include file="$(dirname)/use_sim_time.launch"><arg name="value" value="true"/></include>
    <node unless="$(arg split)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
    <!-- demo_supervisor unpauses the simulation once it is up: so the clock does not race through
         the start-up of the other nodes, and a recording beside the demo begins with its runs. -->
    <include file="$(find fuzzy_visual_servo)/launch/pipeline.launch">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="bond" value="$(arg bond)"/>
      <arg name="rules_dir" value="$(arg rules_dir)"/>
      <arg name="learned_dir" value="$(arg learned_dir)"/>
      <arg name="robot" value="$(arg robot)"/>
      <arg name="scenario" value="$(arg scenario)"/>
      <arg name="real_time_factor" value="$(arg real_time_factor)"/>
      <arg name="start_paused" value="true"/>
      <arg name="law" value="$(arg law)"/>
      <arg name="image" value="$(arg image)"/>
    </include>
    <include file="$(find fuzzy_visual_servo)/launch/servo_markers.launch">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="bond" value="$(arg bond)"/>
    </include>
    <include if="$(arg rviz)" file="$(find fuzzy_visual_servo)/launch/view.launch">
      <arg name="markers" value="false"/>
      <arg name="urdf" value="$(find fuzzy_visual_servo)/urdf/$(arg robot).urdf"/>
    </include>

    <!-- The recorder stops (and closes the bag) with the launch. -->
    <include if="$(eval str(arg('record')) != '')" file="$(find fuzzy_visual_servo)/launch/record.launch">
      <arg name="bag" value="$(arg record)"/>
      <arg name="extra_topics" value="$(arg record_extra_topics)"/>
    </include>

    <!-- Without rviz the supervisor ends the launch when done (SIGINT to roslaunch, a clean end,
         not the red death of a required node); with rviz, closing rviz does. -->
    <node pkg="fuzzy_visual_servo" type="demo_supervisor" name="demo_supervisor" output="screen">
      <rosparam command="load" file="$(find fuzzy_visual_servo)/config/demo_supervisor.yaml"/>
      <param name="scenario_file" value="$(arg scenario)"/>
      <param name="start_count" value="$(arg start_count)"/>
      <param name="summary_file" value="$(arg summary_file)"/>
      <param name="start_delay" value="$(arg start_delay)"/>
      <param name="end_launch" value="$(arg end_launch)"/>
    </node>
  </group>
</launch>
