<launch>
  <!-- Loads the FuzzyEstimator nodelet into an existing manager. features -> estimate -->
  <arg name="manager" doc="name of the nodelet manager to load into"/>
  <arg name="bond" default="true" doc="false in rostests: Debian's nodelet aborts at teardown with bond"/>
  <arg name="rules_dir" default="$(find fuzzy_visual_servo)/config/rules" doc="folder of yaw.yaml, pitch.yaml, range.yaml"/>
  <arg name="params" default="$(find fuzzy_visual_servo)/config/fuzzy_estimator.yaml"/>
  <arg name="bond_flag" value="$(eval '' if str(arg('bond')).lower() == 'true' else '--no-bond')"/>

  <node pkg="nodelet" type="nodelet" name="fuzzy_estimator"
        args="load fuzzy_visual_servo/FuzzyEstimator $(arg manager) $(arg bond_flag)">
    <rosparam command="load" file="$(arg params)"/>
    <param name="yaw_table" value="$(arg rules_dir)/yaw.yaml"/>
    <param name="pitch_table" value="$(arg rules_dir)/pitch.yaml"/>
    <param name="range_table" value="$(arg rules_dir)/range.yaml"/>
  </node>
</launch>
