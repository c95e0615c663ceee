<launch>
  <!-- rviz on a running system or a playing bag (rosbag play -\-clock with /use_sim_time true):
       robot model, TF (the simulator's object beside the estimator's object_estimate), the
       feature overlay and the servo markers. Starts the ServoMarkers nodelet unless told not to
       (demo.launch runs it in its own manager). -->
  <arg name="markers" default="true" doc="start the ServoMarkers nodelet here (false when the pipeline already runs it)"/>
  <arg name="rviz" default="true" doc="false: everything but rviz, for a viewer of your own (the bag-playback test embeds rviz)"/>
  <arg name="use_sim_time" default="true"/>
  <arg name="urdf" default="$(find fuzzy_visual_servo)/urdf/scara.urdf" doc="the robot rviz draws: urdf/scara.urdf, or urdf/free_camera.urdf for the free camera"/>
  <arg name="config" default="$(find fuzzy_visual_servo)/rviz/fuzzy_visual_servo.rviz"/>
  <arg name="ns" default="" doc="namespace to start everything of this file in, relative to the one it is started or included in (empty: that one), e.g. ns:=robot1"/>

  <!-- With ns: this file again inside that namespace, ns cleared (roslaunch refuses an empty one). -->
  <group if="$(eval arg('ns') != '')" ns="$(eval arg('ns') or 'unused')">
    <include file="$(dirname)/view.launch" pass_all_args="true"><arg name="ns" value=""/></include>
  </group>
  <group unless="$(eval arg('ns') != '')">
    <include file="$(dirname)/use_sim_time.launch"><arg name="value" value="$(arg use_sim_time)"/></include>
    <param name="robot_description" textfile="$(arg urdf)"/>

    <include if="$(arg markers)" file="$(find fuzzy_visual_servo)/launch/servo_markers.launch"/>
    <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg config)" required="true"/>
  </group>
</launch>
