<?xml version="1.0"?>
<robot name="bad">
  <link name="base_link"/>
  <link name="link_a">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="j_text" type="revolute">
    <parent link="base_link"/>
    <child link="link_a"/>
    <origin xyz="0 zero 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
  </joint>
</robot>
