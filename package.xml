<?xml version="1.0"?>
<package format="3">
  <name>fuzzy_visual_servo</name>
  <version>0.1.0</version>
  <description>
    Visual servoing with fuzzy logic and fuzzy-membership-function neural networks (Suh and Kim,
    Mechatronics 10, 2000): image features F1..F6 of a square, fuzzy pose estimation, an FMFNN
    approach controller, and a Bullet-simulated SCARA with an eye-in-hand camera.
  </description>
  <maintainer email="maintainers@fuzzy-visual-servo.invalid">fuzzy_visual_servo maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>rosbag</depend>
  <!-- bag_io decompresses bz2 / lz4 chunks to check them before rosbag reads them -->
  <depend>bzip2</depend>
  <depend>roslz4</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>image_transport</depend>
  <depend>cv_bridge</depend>
  <depend>image_geometry</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>yaml-cpp</depend>
  <depend>bullet</depend>
  <depend>urdfdom</depend>
  <!-- ViSP (vpServo): the classic IBVS / PBVS baselines of experiment compare -->
  <depend>libvisp-dev</depend>
  <depend>rosgraph_msgs</depend>
  <depend>roslib</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <depend>visualization_msgs</depend>

  <test_depend>rostest</test_depend>
  <test_depend>image_proc</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <test_depend>libfuzzylite-dev</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
