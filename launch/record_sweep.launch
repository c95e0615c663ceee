<launch>
  <!-- The calibration sweeps on a robot, recorded for `calibrate -\-bag` (issue 24, item 3;
       docs/record_retrain.md, "Calibrating on the robot"): sweep_driver drives the camera through
       the views of the yaw, pitch and range sweeps by camera_twist (geometry_msgs/TwistStamped,
       camera optical frame), measured in TF (world -> camera_optical_frame, world -> object), and
       republishes the images taken at rest at each view; rosbag records them with their
       camera_info, the views and TF. simulate:=true (default) drives the simulated SCARA, which
       also turns the square for the pitch views; simulate:=false drives your robot's twist
       interface (remap camera_twist and camera/*; publish the square's pose as TF `object`) and
       records yaw and range only unless pitch_service names a way to turn the square. The sweep
       options are calibrate's: give the same to `calibrate -\-bag`. Then (identification_samples > 0)
       the identification moves: from rest on the square's normal at each identification distance,
       seeded steps along the line of sight, each image recorded with its command
       (IdentificationCommand on identification_command), for `retrain -\-identify`, which finds the
       robot's command delay and lag from them. Then (linear_move_starts not empty) the linear moves
       of Sec. 5 from each start to T, each image recorded with the plan's clock
       (LinearMoveImage on linear_move_image), for `retrain -\-linear-moves`, which makes the desired
       trajectories F3^R from them. sweeps:=false records the moves alone.
         roslaunch fuzzy_visual_servo record_sweep.launch bag:=/tmp/sweep.bag
         calibrate -\-bag /tmp/sweep.bag -\-out-dir /tmp/tables
         retrain -\-identify -\-bag /tmp/sweep.bag -\-trajectories config/rules/trajectories.yaml -\-out /tmp/trajectories.yaml
         retrain -\-linear-moves -\-bag /tmp/sweep.bag -\-trajectories /tmp/trajectories.yaml -\-out /tmp/robot_trajectories.yaml -\-table config/rules/fmfnn.yaml -\-table-out /tmp/robot_fmfnn.yaml -->
  <arg name="bag" doc="output bag path; absolute, or relative to ROS_HOME (~/.ros)"/>
  <arg name="simulate" default="true" doc="true: the simulated SCARA (sim.launch, driven by camera_twist); false: your robot and camera"/>
  <arg name="scenario" default="$(find fuzzy_visual_servo)/config/scenario_paper.yaml" doc="the simulator's scenario (simulate:=true)"/>
  <arg name="pitch_service" default="$(eval 'scara_sim/set_object_motion' if str(arg('simulate')).lower() == 'true' else '')"
       doc="a fuzzy_visual_servo/SetObjectMotion service that turns the square for the pitch views; empty: no pitch sweep"/>
  <arg name="target_distance" default="0.247" doc="[m] camera to the square's centre for the angle sweeps (T's distance)"/>
  <arg name="beta_max" default="0.436332312998582" doc="[rad] largest angle of the yaw and pitch sweeps (25 deg)"/>
  <arg name="beta_step" default="0.0872664625997165" doc="[rad] their step (5 deg)"/>
  <arg name="angle_frames" default="16" doc="images per angle"/>
  <arg name="range_near" default="0.14" doc="[m] nearest distance of the range sweep"/>
  <arg name="range_far" default="0.38" doc="[m] farthest"/>
  <arg name="range_step" default="0.001" doc="[m] its step"/>
  <arg name="range_frames" default="8" doc="images per distance"/>
  <arg name="sweeps" default="true" doc="drive the calibration sweeps' views"/>
  <arg name="sample_period" default="0.16" doc="[s] the robot's visual period: a twist is the increment over it"/>
  <arg name="identification_samples" default="40" doc="images per identification move (0: no moves)"/>
  <arg name="identification_distances" default="[0.37, 0.33]" doc="[m] camera to the square, along its normal, where each move starts at rest"/>
  <arg name="linear_move_starts" default="[]" doc="[m] starts L_i [[x, y, z], ...] in the world frame of the linear moves to T for `retrain -\-linear-moves`, L_1 first (its move defines D); empty: none. The paper's L1..L4: [[0.130, 0.558, 0.108], [0.150, 0.558, 0.108], [0.170, 0.558, 0.108], [0.190, 0.558, 0.108]]"/>
  <arg name="linear_move_acceleration" default="0.06" doc="[m/s^2] acceleration of the linear moves' trapezoidal speed profile (their top speed: the robot's per-sample limit over sample_period)"/>
  <arg name="end_launch" default="true" doc="the driver ends the launch when every view is recorded (the bag is then closed)"/>
  <arg name="ns" default="" doc="namespace to start everything of this file in, relative to the one it is started or included in (empty: that one), e.g. ns:=robot1"/>

  <!-- With ns: this file again inside that namespace, ns cleared (roslaunch refuses an empty one). -->
  <group if="$(eval arg('ns') != '')" ns="$(eval arg('ns') or 'unused')">
    <include file="$(dirname)/record_sweep.launch" pass_all_args="true"><arg name="ns" value=""/></include>
  </group>
  <group unless="$(eval arg('ns') != '')">
    <include if="$(arg simulate)" file="$(dirname)/sim.launch">
      <arg name="scenario" value="$(arg scenario)"/>
      <arg name="bond" value="false"/>
    </include>
    <!-- After the include, so that it wins: the simulated robot takes the driver's twists. -->
    <param if="$(arg simulate)" name="scara_sim/command_interface" value="camera_twist"/>
    <node pkg="fuzzy_visual_servo" type="sweep_driver" name="sweep_driver" output="screen">
      <param name="pitch_service" value="$(arg pitch_service)"/>
      <param name="target_distance" value="$(arg target_distance)"/>
      <param name="beta_max" value="$(arg beta_max)"/>
      <param name="beta_step" value="$(arg beta_step)"/>
      <param name="angle_frames" value="$(arg angle_frames)"/>
      <param name="range_near" value="$(arg range_near)"/>
      <param name="range_far" value="$(arg range_far)"/>
      <param name="range_step" value="$(arg range_step)"/>
      <param name="range_frames" value="$(arg range_frames)"/>
      <param name="end_launch" value="$(arg end_launch)"/>
      <param name="sweeps" value="$(arg sweeps)"/>
      <param name="sample_period" value="$(arg sample_period)"/>
      <param name="identification_samples" value="$(arg identification_samples)"/>
      <rosparam param="identification_distances" subst_value="true">$(arg identification_distances)</rosparam>
      <rosparam param="linear_move_starts" subst_value="true">$(arg linear_move_starts)</rosparam>
      <param name="linear_move_acceleration" value="$(arg linear_move_acceleration)"/>
    </node>
    <node pkg="rosbag" type="record" name="record_sweep" output="screen"
          args="-O $(arg bag) --lz4 sweep/image_raw sweep/camera_info sweep_view identification_command linear_move_image /tf /tf_static"/>
  </group>
</launch>
