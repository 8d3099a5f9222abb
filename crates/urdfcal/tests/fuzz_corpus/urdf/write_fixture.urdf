<?xml version="1.0" encoding="utf-8"?>
<!-- Fixture for the URDF writer: a Baxter-like arm in odd but valid URDF.
     Everything outside the edited origin values must survive byte for byte,
     including this comment, which mentions <origin xyz="9 9 9" rpy="9 9 9"/>. -->
<robot name="write_fixture" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>

  <link name="base"/>
  <link name="torso">
    <inertial>
      <origin xyz="0.000000 0.000000 0.000000" rpy="0 0 0"/>
      <mass value="35.336455"/>
      <inertia ixx="1.849155" ixy="-0.000354" ixz="-0.154188" iyy="1.662671" iyz="0.003292" izz="0.802239"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <geometry><mesh filename="package://baxter_description/meshes/torso/base_link.DAE"/></geometry>
    </visual>
  </link>
  <link name='mount'/>
  <link name="upper_shoulder">
    <inertial>
      <origin rpy="0 0 0" xyz="0.01783 0.00086 0.19127"/>
      <mass value="5.70044"/>
      <inertia ixx="0.04709102262" ixy="0.00012787556" ixz="0.00614870039" iyy="0.03766976455" iyz="0.00078086899" izz="0.03595988478"/>
    </inertial>
  </link>
  <link name="lower_shoulder"/>
  <link name="upper_elbow"/>
  <link name="lower_elbow"/>
  <link name="upper_forearm"/>
  <link name="lower_forearm"/>
  <link name="wrist"/>
  <link name="hand"/>
  <link name="camera"/>

  <joint name="torso_t0" type="fixed">
    <parent link="base"/>
    <child link="torso"/>
  </joint>
  <!-- odd attribute order and single quotes -->
  <joint name='mount_joint' type='fixed'>
    <origin rpy='0 0 0.7854' xyz='0.024645 0.219645 0.118588'/>
    <parent link='torso'/>
    <child link='mount'/>
  </joint>
  <joint name="s0" type="revolute">
    <origin rpy="0 0 0" xyz="0.055695 0 0.011038"/>
    <axis xyz="0 0 1"/>
    <parent link="mount"/>
    <child link="upper_shoulder"/>
    <limit effort="50.0" lower="-1.70167993878" upper="1.70167993878" velocity="1.5"/>
  </joint>
  <joint name="s1" type="revolute">
    <origin rpy="-1.57079632679 0 0" xyz="0.069 0 0.27035"/>
    <axis xyz="0 0 1"/>
    <parent link="upper_shoulder"/>
    <child link="lower_shoulder"/>
    <limit effort="50.0" lower="-2.147" upper="1.047" velocity="1.5"/>
  </joint>
  <!-- only xyz -->
  <joint name="e0" type="revolute">
    <origin xyz="0.102 0 0"/>
    <axis xyz="0 0 1"/>
    <parent link="lower_shoulder"/>
    <child link="upper_elbow"/>
    <limit effort="50.0" lower="-3.05417993878" upper="3.05417993878" velocity="1.5"/>
  </joint>
  <!-- gimbal lock: pitch -pi/2; multi-line origin tag -->
  <joint name="e1" type="revolute">
    <origin
        rpy="-1.57079632679 -1.57079632679 0"
        xyz="0.069 0 0.26242" />
    <axis xyz="0 0 1"/>
    <parent link="upper_elbow"/>
    <child link="lower_elbow"/>
    <limit effort="50.0" lower="-0.05" upper="2.618" velocity="1.5"/>
  </joint>
  <joint name="w0" type="revolute">
	<origin rpy="1.57079632679 0 0"   xyz="0.10359 0  0"/>
	<axis xyz="0 0 1"/>
	<parent link="lower_elbow"/>
	<child link="upper_forearm"/>
	<limit effort="15.0" lower="-3.059" upper="3.059" velocity="4"/>
  </joint>
  <joint name="w1" type="revolute">
    <origin rpy="-1.57079632679 -1.57079632679 0" xyz="0.01 0 0.2707"/>
    <axis xyz="0 0 1"/>
    <parent link="upper_forearm"/>
    <child link="lower_forearm"/>
    <limit effort="15.0" lower="-1.57079632679" upper="2.094" velocity="4"/>
  </joint>
  <!-- no origin at all -->
  <joint name="w2" type="continuous">
    <axis xyz="0 0 1"/>
    <parent link="lower_forearm"/>
    <child link="wrist"/>
  </joint>
  <joint
      name="hand_joint"
      type="fixed"><parent link="wrist"/><child link="hand"/></joint>
  <joint name="camera_joint" type="fixed">
    <origin xyz="0.03825 0.012 0.015355" rpy="0 0 -1.57079632679"/>
    <parent link="hand"/>
    <child link="camera"/>
  </joint>

  <transmission name="s0_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="s0"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="s0_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <gazebo reference="upper_shoulder">
    <material>Gazebo/Grey</material>
  </gazebo>
  <gazebo>
    <plugin name="ros_control" filename="libgazebo_ros_control.so">
      <robotNamespace>/robot</robotNamespace>
      <config><![CDATA[<origin xyz="1 2 3"/> & other <raw> text]]></config>
    </plugin>
  </gazebo>
</robot>
