<launch>
  <!-- Sets /use_sim_time for this launch and puts it back as the master had it when the launch
       ends (use_sim_time_guard): a simulator's launch beside a roscore of the user's leaves
       nothing behind. The value before is read while roslaunch reads the files, before it sets
       any parameter of its own; "unset" where there was none or no master yet. -->
  <arg name="value" default="true" doc="the /use_sim_time of this launch: true (simulated time, /clock) or false"/>
  <arg name="ns" default="" doc="namespace to start everything of this file in, relative to the one it is started or included in (empty: that one), e.g. ns:=robot1"/>

  <!-- With ns: this file again inside that namespace, ns cleared (roslaunch refuses an empty one). -->
  <group if="$(eval arg('ns') != '')" ns="$(eval arg('ns') or 'unused')">
    <include file="$(dirname)/use_sim_time.launch" pass_all_args="true"><arg name="ns" value=""/></include>
  </group>
  <group unless="$(eval arg('ns') != '')">
    <param name="/use_sim_time" value="$(arg value)"/>
    <!-- Anonymous: sim.launch and demo.launch may both include this file in one launch. -->
    <node pkg="fuzzy_visual_servo" type="use_sim_time_guard" name="$(anon use_sim_time_guard)">
      <param name="before" command="/bin/sh -c 'rosparam get /use_sim_time 2> /dev/null || echo unset'"/>
    </node>
  </group>
</launch>
