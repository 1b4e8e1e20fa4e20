<?xml version="1.0"?>
<robot name="bad">
  <link name="base_link"/>
  <link name="link_a">
    <inertial>
  </link>
</robot>
