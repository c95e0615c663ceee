<launch>
  <!-- Loads the ServoController nodelet into an existing manager, or runs it standalone when no
       manager is given.
       features + estimate -> camera_motion, servo_state, trajectory_samples -->
  <arg name="manager" default="" doc="name of the nodelet manager to load into; empty: a standalone nodelet in its own process"/>
  <arg name="bond" default="true" doc="false in rostests: Debian's nodelet aborts at teardown with bond"/>
  <arg name="rules_dir" default="$(find fuzzy_visual_servo)/config/rules"
       doc="folder of fmfnn.yaml, trajectories.yaml and the estimator's range.yaml"/>
  <arg name="fmfnn_file" default="$(arg rules_dir)/fmfnn.yaml" doc="learned FMFNN set (Eq. 4, 12)"/>
  <arg name="trajectory_library_file" default="$(arg rules_dir)/trajectories.yaml"
       doc="desired feature trajectories keyed by delta_F3 (Sec. 3)"/>
  <arg name="range_table" default="$(arg rules_dir)/range.yaml" doc="the estimator's F3_hat -> Z table (Eq. 18)"/>
  <arg name="params" default="$(find fuzzy_visual_servo)/config/servo_controller.yaml"/>
  <arg name="law" default="predictive"
       doc="control law, config/law_LAW.yaml: paper (Eq. 14-24 on the image as it is) or predictive (the motion under way predicted)"/>
  <arg name="pitch_and_roll_actuated" default="false"
       doc="true where the robot executes pitch and roll (the free camera): deltaX4 (Eq. 23) and deltaX6 (F6) are then commanded"/>
  <arg name="bond_flag" value="$(eval '' if str(arg('bond')).lower() == 'true' else '--no-bond')"/>
  <arg name="command" value="$(eval 'standalone' if arg('manager') == '' else 'load')"/>
  <arg name="ns" default="" doc="namespace to start everything of this file in, relative to the one it is started or included in (empty: that one), e.g. ns:=robot1"/>

  <!-- With ns: this file again inside that namespace, ns cleared (roslaunch refuses an empty one). -->
  <group if="$(eval arg('ns') != '')" ns="$(eval arg('ns') or 'unused')">
    <include file="$(dirname)/servo_controller.launch" pass_all_args="true"><arg name="ns" value=""/></include>
  </group>
  <group unless="$(eval arg('ns') != '')">
    <node pkg="nodelet" type="nodelet" name="servo_controller"
          args="$(arg command) fuzzy_visual_servo/ServoController $(arg manager) $(arg bond_flag)">
      <rosparam command="load" file="$(arg params)"/>
      <rosparam command="load" file="$(find fuzzy_visual_servo)/config/law_$(arg law).yaml"/>
      <param name="fmfnn_file" value="$(arg fmfnn_file)"/>
      <param name="trajectory_library_file" value="$(arg trajectory_library_file)"/>
      <param name="range_table" value="$(arg range_table)"/>
      <param name="pitch_and_roll_actuated" value="$(arg pitch_and_roll_actuated)"/>
    </node>
  </group>
</launch>
