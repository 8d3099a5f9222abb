<?xml version="1.0"?>
<!DOCTYPE robot>
<robot name="crlf" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <!-- a comment -->
  <link name="base"><inertial><origin xyz="0 0 0.1"/><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="l1"/>
  <link name="l2"/>
  <xacro:property name="p" value="1"/>
  <joint name="j1" type="prismatic"><parent link="base"/><child link="l1"/><axis xyz="1 1 0"/><limit lower="0" upper="0.5"/></joint>
  <joint name="j2" type="continuous">
    <parent link="l1"/>
    <child link="l2"/>
    <origin rpy="0.1	0.2
0.3" xyz='+.5 -0 1e-3' />
    <mimic joint="j1" multiplier="2" offset="0.1"/>
  </joint>
</robot>
