<launch>
  <!-- Loads the FuzzyEstimator nodelet into an existing manager, or runs it standalone when no
       manager is given. features -> estimate -->
  <arg name="manager" default="" doc="name of the nodelet manager to load into; empty: a standalone nodelet in its own process"/>
  <arg name="bond" default="true" doc="false in rostests: Debian's nodelet aborts at teardown with bond"/>
  <arg name="rules_dir" default="$(find fuzzy_visual_servo)/config/rules" doc="folder of yaw.yaml, pitch.yaml, range.yaml"/>
  <arg name="params" default="$(find fuzzy_visual_servo)/config/fuzzy_estimator.yaml"/>
  <arg name="bond_flag" value="$(eval '' if str(arg('bond')).lower() == 'true' else '--no-bond')"/>
  <arg name="command" value="$(eval 'standalone' if arg('manager') == '' else 'load')"/>
  <arg name="ns" default="" doc="namespace to start everything of this file in, relative to the one it is started or included in (empty: that one), e.g. ns:=robot1"/>

  <!-- With ns: this file again inside that namespace, ns cleared (roslaunch refuses an empty one). -->
  <group if="$(eval arg('ns') != '')" ns="$(eval arg('ns') or 'unused')">
    <include file="$(dirname)/fuzzy_estimator.launch" pass_all_args="true"><arg name="ns" value=""/></include>
  </group>
  <group unless="$(eval arg('ns') != '')">
    <node pkg="nodelet" type="nodelet" name="fuzzy_estimator"
          args="$(arg command) fuzzy_visual_servo/FuzzyEstimator $(arg manager) $(arg bond_flag)">
      <rosparam command="load" file="$(arg params)"/>
      <param name="yaw_table" value="$(arg rules_dir)/yaw.yaml"/>
      <param name="pitch_table" value="$(arg rules_dir)/pitch.yaml"/>
      <param name="range_table" value="$(arg rules_dir)/range.yaml"/>
    </node>
  </group>
</launch>
