<?xml version="1.0"?>
<!--
  gravity_robot.urdf: test_robot.urdf with masses in its side branches, for the gravity
  torque tests (side_link2 behind the movable side joint side_j, sensor_link on a fixed
  joint, flange after the last movable joint, a gripper subtree off tool_link with a
  prismatic finger). Kinematics identical to test_robot.urdf.

  urdfcal test robot: a made-up six-joint chain world -> ... -> tool_link that exercises
  every case the kinematics must handle. Not a real robot; numbers are arbitrary.

  Chain (world -> tool_link), movable joints j1 ... j6:
    world -fixed mount (rpy)-> base_link
          -j1 revolute, axis 0.267 -0.534 0.802 (not normalised in the file)-> link1
          -j2 revolute, no <origin>, axis 1 1 0 (not normalised)-> link2
          -f2a fixed, rpy with pitch -1.57079632679-> link2a
          -f2b fixed, origin with xyz only (two consecutive fixed joints)-> link2b
          -j3 prismatic, tilted axis 0.3 0.4 1.2-> link3
          -j4 continuous, axis -0.2 0.9 0.4-> link4
          -f4 fixed-> link4a
          -j5 revolute, origin pitch -1.57079632679, axis 0 0 1-> link5
          -j6 revolute, no <axis> (default 1 0 0)-> link6
          -flange_joint fixed, origin with rpy only-> flange
          -tool_joint fixed-> tool_link
  Side branches (not on the chain): world -> camera_link (fixed);
    link3 -> side_link1 (revolute side_j, axis -1 0 0) -> side_link2 (fixed side_f);
    link5 -> sensor_link (fixed sensor_joint).
  Elements are deliberately not in chain order (joints before some links, shuffled).
-->
<robot name="urdfcal_test_robot">
  <link name="world"/>
  <link name="base_link">
    <inertial>
      <origin rpy="0.1 0 0.2" xyz="0.01 0.02 0.05"/>
      <mass value="4.2"/>
      <inertia ixx="0.02" ixy="0.001" ixz="-0.002" iyy="0.025" iyz="0.0005" izz="0.018"/>
    </inertial>
  </link>
  <joint name="mount" type="fixed">
    <origin rpy="0.05 -0.1 0.7" xyz="0.12 -0.34 0.56"/>
    <parent link="world"/>
    <child link="base_link"/>
  </joint>
  <joint name="j1" type="revolute">
    <origin rpy="0.3 0.2 -0.4" xyz="0.02 -0.015 0.21"/>
    <axis xyz="0.267 -0.534 0.802"/>
    <parent link="base_link"/>
    <child link="link1"/>
    <limit effort="80.0" lower="-2.5" upper="2.0" velocity="1.5"/>
    <dynamics damping="0.5" friction="0.1"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0.1"/>
      <mass value="2.5"/>
      <inertia ixx="0.011" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <axis xyz="1 1 0"/>
    <parent link="link1"/>
    <child link="link2"/>
    <limit effort="60.0" lower="-1.2" upper="1.9" velocity="1.5"/>
  </joint>
  <joint name="f2b" type="fixed">
    <origin xyz="0.31 0.025 -0.04"/>
    <parent link="link2a"/>
    <child link="link2b"/>
  </joint>
  <joint name="f2a" type="fixed">
    <origin rpy="0.25 -1.57079632679 -0.6" xyz="0.05 0.0 0.12"/>
    <parent link="link2"/>
    <child link="link2a"/>
  </joint>
  <link name="link2"/>
  <link name="link2a"/>
  <link name="link2b">
    <inertial>
      <origin rpy="0 0.5 0" xyz="0.15 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <link name="camera_link">
    <inertial>
      <origin rpy="0.3 -0.2 0.1" xyz="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="camera_joint" type="fixed">
    <origin rpy="-0.2 0.35 3.0" xyz="1.2 0.4 1.5"/>
    <parent link="world"/>
    <child link="camera_link"/>
  </joint>
  <joint name="j3" type="prismatic">
    <origin rpy="-0.7 0.15 1.1" xyz="0.18 -0.05 0.03"/>
    <axis xyz="0.3 0.4 1.2"/>
    <parent link="link2b"/>
    <child link="link3"/>
    <limit effort="200.0" lower="-0.1" upper="0.25" velocity="0.3"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0.05"/>
      <mass value="1.1"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="side_j" type="revolute">
    <origin rpy="0.9 -0.3 0.2" xyz="0.0 0.08 0.02"/>
    <axis xyz="-1 0 0"/>
    <parent link="link3"/>
    <child link="side_link1"/>
    <limit effort="5.0" lower="-0.5" upper="0.5" velocity="1.0"/>
  </joint>
  <link name="side_link1"/>
  <joint name="side_f" type="fixed">
    <origin rpy="0.1 0.1 0.1" xyz="0.04 0 0"/>
    <parent link="side_link1"/>
    <child link="side_link2"/>
  </joint>
  <link name="side_link2">
    <inertial>
      <origin rpy="0.3 -0.2 0.1" xyz="0.03 -0.02 0.04"/>
      <mass value="0.7"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="j4" type="continuous">
    <origin rpy="1.3 -0.45 0.05" xyz="0.0 0.02 0.095"/>
    <axis xyz="-0.2 0.9 0.4"/>
    <parent link="link3"/>
    <child link="link4"/>
    <limit effort="30.0" velocity="3.0"/>
  </joint>
  <link name="link4"/>
  <joint name="f4" type="fixed">
    <origin rpy="-0.35 0.6 -2.2" xyz="0.07 -0.03 0.11"/>
    <parent link="link4"/>
    <child link="link4a"/>
  </joint>
  <link name="link4a"/>
  <joint name="j5" type="revolute">
    <origin rpy="0.4 -1.57079632679 -0.7" xyz="0.015 0.0 0.16"/>
    <axis xyz="0 0 1"/>
    <parent link="link4a"/>
    <child link="link5"/>
    <limit effort="20.0" lower="-2.9" upper="2.9" velocity="2.0"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0008" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <joint name="sensor_joint" type="fixed">
    <origin rpy="3.14159265359 0 0" xyz="0.02 0.03 0"/>
    <parent link="link5"/>
    <child link="sensor_link"/>
  </joint>
  <link name="sensor_link">
    <inertial>
      <origin rpy="0.3 -0.2 0.1" xyz="-0.01 0.05 0.02"/>
      <mass value="0.35"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="j6" type="revolute">
    <origin rpy="-0.15 0.3 0.85" xyz="0.0 -0.01 0.09"/>
    <parent link="link5"/>
    <child link="link6"/>
    <limit effort="10.0" lower="-3.0" upper="1.5" velocity="2.5"/>
  </joint>
  <link name="link6"/>
  <joint name="flange_joint" type="fixed">
    <origin rpy="0.2 -0.25 1.0"/>
    <parent link="link6"/>
    <child link="flange"/>
  </joint>
  <link name="flange">
    <inertial>
      <origin rpy="0.3 -0.2 0.1" xyz="0.0 0.01 0.03"/>
      <mass value="0.45"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <origin rpy="-0.5 0.1 0.3" xyz="0.01 0.02 0.1586"/>
    <parent link="flange"/>
    <child link="tool_link"/>
  </joint>
  <link name="tool_link">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0.02"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>

  <joint name="gripper_joint" type="fixed">
    <origin rpy="0 0 0.4" xyz="0 0 0.05"/>
    <parent link="tool_link"/>
    <child link="gripper"/>
  </joint>
  <link name="gripper">
    <inertial>
      <origin rpy="0.3 -0.2 0.1" xyz="0.01 0 0.04"/>
      <mass value="0.8"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="finger_joint" type="prismatic">
    <origin rpy="0 0 0" xyz="0.02 0 0.06"/>
    <axis xyz="0 1 0"/>
    <parent link="gripper"/>
    <child link="finger"/>
    <limit effort="10" lower="-0.01" upper="0.03" velocity="0.1"/>
  </joint>
  <link name="finger">
    <inertial>
      <origin rpy="0.3 -0.2 0.1" xyz="0 0.01 0.02"/>
      <mass value="0.15"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
</robot>

