<launch>
  <!-- Loads the ServoMarkers nodelet into an existing manager, or runs it standalone when no
       manager is given. servo_state + camera_info + TF -> servo_markers (object_estimate is the FuzzyEstimator's TF) -->
  <arg name="manager" default="" doc="name of the nodelet manager to load into; empty: a standalone nodelet"/>
  <arg name="bond" default="true" doc="false in rostests: Debian's nodelet aborts at teardown with bond"/>
  <arg name="params" default="$(find fuzzy_visual_servo)/config/servo_markers.yaml"/>
  <arg name="bond_flag" value="$(eval '' if str(arg('bond')).lower() == 'true' else '--no-bond')"/>
  <arg name="command" value="$(eval 'standalone' if arg('manager') == '' else 'load')"/>

  <node pkg="nodelet" type="nodelet" name="servo_markers"
        args="$(arg command) fuzzy_visual_servo/ServoMarkers $(arg manager) $(arg bond_flag)">
    <rosparam command="load" file="$(arg params)"/>
  </node>
</launch>
