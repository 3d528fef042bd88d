<?xml version="1.0"?>
<!-- A small floating-base leg using every URDF joint type exodyn reads except planar
     (floating, revolute, continuous, prismatic, fixed), with inertial frames rotated by rpy.
     Made by hand for exodyn's tests; reference dynamics in leg_pinocchio.json. -->
<robot name="leg">
  <link name="pelvis">
    <inertial>
      <origin xyz="0.01 0.02 -0.03" rpy="0.1 -0.2 0.3"/>
      <mass value="11.0"/>
      <inertia ixx="0.10" ixy="0.001" ixz="-0.002" iyy="0.09" iyz="0.003" izz="0.08"/>
    </inertial>
    <visual><geometry><box size="0.2 0.3 0.1"/></geometry></visual>
  </link>
  <link name="thigh">
    <inertial>
      <origin xyz="0 0 -0.18" rpy="0 0 0"/>
      <mass value="7.0"/>
      <inertia ixx="0.11" ixy="0" ixz="0" iyy="0.11" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <link name="shank">
    <inertial>
      <origin xyz="0.005 0 -0.17" rpy="0.05 0.02 -0.1"/>
      <mass value="3.2"/>
      <inertia ixx="0.04" ixy="0.0005" ixz="0" iyy="0.041" iyz="0.0002" izz="0.005"/>
    </inertial>
  </link>
  <link name="sleeve">
    <inertial>
      <origin xyz="0 0.01 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0008"/>
    </inertial>
  </link>
  <link name="foot">
    <inertial>
      <origin xyz="0.05 0 -0.03" rpy="0 0.3 0"/>
      <mass value="1.1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.0045"/>
    </inertial>
  </link>
  <link name="toe_marker"/>
  <joint name="root" type="floating">
    <parent link="world_anchor"/>
    <child link="pelvis"/>
  </joint>
  <link name="world_anchor"/>
  <joint name="hip" type="revolute">
    <parent link="pelvis"/>
    <child link="thigh"/>
    <origin xyz="0 -0.09 -0.07" rpy="0.05 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="2" effort="100" velocity="5"/>
  </joint>
  <joint name="knee" type="continuous">
    <parent link="thigh"/>
    <child link="shank"/>
    <origin xyz="0 0 -0.40" rpy="0 0 0.1"/>
    <axis xyz="0 0.6 0.8"/>
  </joint>
  <joint name="sleeve_slide" type="prismatic">
    <parent link="shank"/>
    <child link="sleeve"/>
    <origin xyz="0.03 0 -0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.05" effort="100" velocity="1"/>
  </joint>
  <joint name="ankle" type="revolute">
    <parent link="shank"/>
    <child link="foot"/>
    <origin xyz="0 0 -0.41" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="100" velocity="5"/>
  </joint>
  <joint name="toe_fix" type="fixed">
    <parent link="foot"/>
    <child link="toe_marker"/>
    <origin xyz="0.15 0 -0.05" rpy="0 0 0"/>
  </joint>
</robot>
