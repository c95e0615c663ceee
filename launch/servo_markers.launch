<launch>
  <!-- Loads the ServoMarkers nodelet into an existing manager, or runs it standalone when no
       manager is given. servo_state + camera_info + TF -> servo_markers (object_estimate is the FuzzyEstimator's TF) -->
  <arg name="manager" default="" doc="name of the nodelet manager to load into; empty: a standalone nodelet"/>
  <arg name="bond" default="true" doc="false in rostests: Debian's nodelet aborts at teardown with bond"/>
  <arg name="params" default="$(find fuzzy_visual_servo)/config/servo_markers.yaml"/>
  <arg name="bond_flag" value="$(eval '' if str(arg('bond')).lower() == 'true' else '--no-bond')"/>
  <arg name="command" value="$(eval 'standalone' if arg('manager') == '' else 'load')"/>
  <arg name="ns" default="" doc="namespace to start everything of this file in, relative to the one it is started or included in (empty: that one), e.g. ns:=robot1"/>

  <!-- With ns: this file again inside that namespace, ns cleared (roslaunch refuses an empty one). -->
  <group if="$(eval arg('ns') != '')" ns="$(eval arg('ns') or 'unused')">
    <include file="$(dirname)/servo_markers.launch" pass_all_args="true"><arg name="ns" value=""/></include>
  </group>
  <group unless="$(eval arg('ns') != '')">
    <node pkg="nodelet" type="nodelet" name="servo_markers"
          args="$(arg command) fuzzy_visual_servo/ServoMarkers $(arg manager) $(arg bond_flag)">
      <rosparam command="load" file="$(arg params)"/>
    </node>
  </group>
</launch>
