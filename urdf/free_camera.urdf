<?xml version="1.0"?>
<!-- The six-DOF free camera of config/scenario_free_camera.yaml, for rviz's RobotModel only: one
     link, camera_link, which ScaraSim places itself (world -> camera_link on TF), drawn as the
     scenario's body, a 5 cm cube (robot.size). The simulator does not read this file: its body
     is a Bullet rigid body of the scenario's mass and size (docs/simulator.md). -->
<robot name="free_camera">
  <material name="camera_grey">
    <color rgba="0.35 0.35 0.38 1.0"/>
  </material>
  <link name="camera_link">
    <visual>
      <geometry>
        <box size="0.05 0.05 0.05"/>
      </geometry>
      <material name="camera_grey"/>
    </visual>
  </link>
</robot>
