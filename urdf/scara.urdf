<?xml version="1.0"?>
<!--
  Four-axis SCARA with an eye-in-hand camera, after the robot of Suh & Kim (2000), Sec. 5
  (a Samsung SPR-600 carrying a B/W CCD camera on its rolling S-axis, line of sight in the
  horizontal plane). The paper gives no dimensions; these are ours, chosen so that the camera
  reaches the paper's workspace (docs/simulator.md, "Robot model"):
    shoulder height 0.60 m, links 0.55 m and 0.45 m, quill stroke 0.46 m (down),
    camera 0.04 m in front of and 0.06 m below the roll flange.
  The simulator reads everything from this file: joint origins, axes, limits, masses, inertias.
  Inertias are about each link's centre of mass in the link frame (principal axes aligned with
  the link frame), box or cylinder approximations of aluminium links.
  Frames: base_link is the "robot" frame of the paper (z up); camera_link follows REP 103
  (x forward along the line of sight, z up); camera_optical_frame is REP 103's optical frame
  (z forward, x right, y down).
-->
<robot name="scara">
  <material name="grey"><color rgba="0.6 0.6 0.65 1.0"/></material>
  <material name="orange"><color rgba="0.9 0.5 0.1 1.0"/></material>
  <material name="black"><color rgba="0.1 0.1 0.1 1.0"/></material>

  <!-- The column is bolted to the floor: no <inertial>, which also keeps KDL (robot_state_publisher)
       from warning about an inertia on the root link. -->
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.28" rpy="0 0 0"/>
      <geometry><cylinder radius="0.10" length="0.56"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <!-- Shoulder: vertical axis at the top of the column. -->
  <joint name="theta1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.60" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="300.0" velocity="3.0"/>
    <dynamics damping="0.5" friction="0.0"/>
  </joint>

  <link name="link1">
    <inertial>
      <origin xyz="0.275 0 0" rpy="0 0 0"/>
      <mass value="12.0"/>
      <inertia ixx="0.0244" ixy="0" ixz="0" iyy="0.3125" iyz="0" izz="0.3169"/>
    </inertial>
    <visual>
      <origin xyz="0.275 0 0" rpy="0 0 0"/>
      <geometry><box size="0.55 0.12 0.10"/></geometry>
      <material name="orange"/>
    </visual>
  </link>

  <!-- Elbow: vertical axis at the end of the first link. -->
  <joint name="theta2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.55 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="150.0" velocity="3.0"/>
    <dynamics damping="0.3" friction="0.0"/>
  </joint>

  <link name="link2">
    <inertial>
      <origin xyz="0.225 0 0" rpy="0 0 0"/>
      <mass value="8.0"/>
      <inertia ixx="0.01093" ixy="0" ixz="0" iyy="0.1393" iyz="0" izz="0.1417"/>
    </inertial>
    <visual>
      <origin xyz="0.225 0 0.09" rpy="0 0 0"/>
      <geometry><box size="0.45 0.10 0.08"/></geometry>
      <material name="orange"/>
    </visual>
  </link>

  <!-- Quill: vertical ball-screw spline at the end of the second link; positive d3 lowers it. -->
  <joint name="d3" type="prismatic">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.45 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.0" upper="0.46" effort="300.0" velocity="1.0"/>
    <dynamics damping="2.0" friction="0.0"/>
  </joint>

  <link name="link3">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.06007" ixy="0" ixz="0" iyy="0.06007" iyz="0" izz="0.000144"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.012" length="0.60"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <!-- Roll (the paper's S-axis): vertical axis at the bottom of the quill. -->
  <joint name="theta4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="20.0" velocity="6.0"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>

  <link name="link4">
    <inertial>
      <origin xyz="0.02 0 -0.03" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry>
      <material name="grey"/>
    </visual>
    <visual>
      <origin xyz="0.02 0 -0.035" rpy="0 0 0"/>
      <geometry><box size="0.06 0.03 0.05"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <!-- Camera on the roll flange, line of sight horizontal (along camera_link x). -->
  <joint name="camera_joint" type="fixed">
    <parent link="link4"/>
    <child link="camera_link"/>
    <origin xyz="0.04 0 -0.06" rpy="0 0 0"/>
  </joint>

  <link name="camera_link">
    <inertial>
      <origin xyz="-0.02 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.00003" ixy="0" ixz="0" iyy="0.000057" iyz="0" izz="0.000057"/>
    </inertial>
    <visual>
      <origin xyz="-0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.03 0.03"/></geometry>
      <material name="black"/>
    </visual>
  </link>

  <joint name="camera_optical_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>

  <link name="camera_optical_frame"/>
</robot>
