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
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>
  <param name="robot_description" textfile="$(arg urdf)"/>

  <include if="$(arg markers)" file="$(find fuzzy_visual_servo)/launch/servo_markers.launch"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg config)" required="true"/>
</launch>
