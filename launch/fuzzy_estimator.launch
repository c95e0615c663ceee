<launch>
  <!-- Loads the FuzzyEstimator nodelet into an existing manager, or runs it standalone when no
       manager is given. features -> estimate -->
  <arg name="manager" default="" doc="name of the nodelet manager to load into; empty: a standalone nodelet in its own process"/>
  <arg name="bond" default="true" doc="false in rostests: Debian's nodelet aborts at teardown with bond"/>
  <arg name="rules_dir" default="$(find fuzzy_visual_servo)/config/rules" doc="folder of yaw.yaml, pitch.yaml, range.yaml"/>
  <arg name="params" default="$(find fuzzy_visual_servo)/config/fuzzy_estimator.yaml"/>
  <arg name="bond_flag" value="$(eval '' if str(arg('bond')).lower() == 'true' else '--no-bond')"/>
  <arg name="command" value="$(eval 'standalone' if arg('manager') == '' else 'load')"/>

  <node pkg="nodelet" type="nodelet" name="fuzzy_estimator"
        args="$(arg command) fuzzy_visual_servo/FuzzyEstimator $(arg manager) $(arg bond_flag)">
    <rosparam command="load" file="$(arg params)"/>
    <param name="yaw_table" value="$(arg rules_dir)/yaw.yaml"/>
    <param name="pitch_table" value="$(arg rules_dir)/pitch.yaml"/>
    <param name="range_table" value="$(arg rules_dir)/range.yaml"/>
  </node>
</launch>
