<?xml version="1.0"?>
<!-- 7-DOF Panda-like arm: the project's default robot. Kinematics and limits follow the
     Franka Emika Panda datasheet; inertias are solid-cylinder approximations with the
     Panda's link masses. Base base_link, tip tcp (single leaf). -->
<robot name="arm7">
  <link name="base_link">
    <inertial>
      <origin xyz="-0.041 0.0 0.05" rpy="0 0 0"/>
      <mass value="0.63"/>
      <inertia ixx="0.001528" ixy="0" ixz="0" iyy="0.001528" iyz="0" izz="0.001544"/>
    </inertial>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0.0 -0.04 -0.05" rpy="0.1 0 0"/>
      <mass value="4.97"/>
      <inertia ixx="0.030358" ixy="0" ixz="0" iyy="0.030358" iyz="0" izz="0.008946"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.0 -0.07 0.03" rpy="0 0 0"/>
      <mass value="0.65"/>
      <inertia ixx="0.002752" ixy="0" ixz="0" iyy="0.00117" iyz="0" izz="0.002752"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.04 0.03 -0.07" rpy="0 -0.3 0"/>
      <mass value="3.23"/>
      <inertia ixx="0.013674" ixy="0" ixz="0" iyy="0.013674" iyz="0" izz="0.005814"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="-0.05 0.1 0.03" rpy="0 0 0.2"/>
      <mass value="3.59"/>
      <inertia ixx="0.017711" ixy="0" ixz="0" iyy="0.006462" iyz="0" izz="0.017711"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0.0 0.04 -0.1" rpy="0 0 0"/>
      <mass value="1.23"/>
      <inertia ixx="0.007175" ixy="0" ixz="0" iyy="0.007175" iyz="0" izz="0.001538"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0.06 -0.01 -0.01" rpy="0.2 0 0"/>
      <mass value="1.67"/>
      <inertia ixx="0.002088" ixy="0" ixz="0" iyy="0.003048" iyz="0" izz="0.003048"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.61"/>
  </joint>
  <link name="link7">
    <inertial>
      <origin xyz="0.01 0.0 0.07" rpy="0 0 0"/>
      <mass value="0.74"/>
      <inertia ixx="0.000769" ixy="0" ixz="0" iyy="0.000769" iyz="0" izz="0.000749"/>
    </inertial>
  </link>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <link name="flange"/>
  <joint name="flange_joint" type="fixed">
    <parent link="link7"/>
    <child link="flange"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0.0 0.0 0.04" rpy="0 0 0"/>
      <mass value="0.73"/>
      <inertia ixx="0.002598" ixy="0" ixz="0" iyy="0.000328" iyz="0" izz="0.002598"/>
    </inertial>
  </link>
  <joint name="hand_joint" type="fixed">
    <parent link="flange"/>
    <child link="hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
  </joint>
  <link name="tcp"/>
  <joint name="tcp_joint" type="fixed">
    <parent link="hand"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>
</robot>
