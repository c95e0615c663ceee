<launch>
  <!-- The simulated SCARA (or, robot:=free_camera, the six-DOF free camera) and camera in an
       existing nodelet manager (or standalone when no manager is given), plus, for the SCARA,
       robot_state_publisher for the link TF. The simulator drives /clock:
       a manager given must run with /use_sim_time true; standalone, this file sets it. -->
  <arg name="manager" default="" doc="name of the nodelet manager to load into; empty: a standalone nodelet in its own process"/>
  <arg name="bond" default="true" doc="false in rostests: Debian's nodelet aborts at teardown with bond"/>
  <arg name="robot" default="scara"
       doc="scara (the paper's; config/scenario_paper.yaml) or free_camera (six DOF; config/scenario_free_camera.yaml): must match the scenario's robot.kind"/>
  <arg name="scenario" default="$(eval find('fuzzy_visual_servo') + ('/config/scenario_free_camera.yaml' if arg('robot') == 'free_camera' else '/config/scenario_paper.yaml'))"/>
  <arg name="urdf" default="$(find fuzzy_visual_servo)/urdf/scara.urdf"/>
  <arg name="real_time_factor" default="0.0" doc="simulated seconds per wall second; 0 = as fast as possible"/>
  <arg name="start_paused" default="false" doc="true: the simulation waits for the unpause_physics service before its first step"/>
  <arg name="params" default="$(find fuzzy_visual_servo)/config/scara_sim.yaml"/>
  <arg name="bond_flag" value="$(eval '' if str(arg('bond')).lower() == 'true' else '--no-bond')"/>
  <arg name="command" value="$(eval 'standalone' if arg('manager') == '' else 'load')"/>
  <arg name="ns" default="" doc="namespace to start everything of this file in, relative to the one it is started or included in (empty: that one), e.g. ns:=robot1"/>

  <!-- With ns: this file again inside that namespace, ns cleared (roslaunch refuses an empty one). -->
  <group if="$(eval arg('ns') != '')" ns="$(eval arg('ns') or 'unused')">
    <include file="$(dirname)/sim.launch" pass_all_args="true"><arg name="ns" value=""/></include>
  </group>
  <group unless="$(eval arg('ns') != '')">
    <include if="$(eval arg('manager') == '')" file="$(dirname)/use_sim_time.launch"><arg name="value" value="true"/></include>
    <param if="$(eval arg('robot') == 'scara')" name="robot_description" textfile="$(arg urdf)"/>
    <!-- rviz's RobotModel of the free camera: its one link, which the simulator places on TF. -->
    <param if="$(eval arg('robot') == 'free_camera')" name="robot_description"
           textfile="$(find fuzzy_visual_servo)/urdf/free_camera.urdf"/>
    <node pkg="nodelet" type="nodelet" name="scara_sim" args="$(arg command) fuzzy_visual_servo/ScaraSim $(arg manager) $(arg bond_flag)">
      <rosparam command="load" file="$(arg params)"/>
      <param name="scenario_file" value="$(arg scenario)"/>
      <param name="urdf_file" value="$(arg urdf)"/>
      <param name="real_time_factor" value="$(arg real_time_factor)"/>
      <param name="start_paused" value="$(arg start_paused)"/>
    </node>
    <!-- The free camera has no joints: the simulator publishes world -> camera_link itself. -->
    <node if="$(eval arg('robot') == 'scara')" pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher"/>
  </group>
</launch>
