<?xml version="1.0"?>
<robot name="no_size">
  <link name="a">
    <collision>
      <geometry><box/></geometry>
    </collision>
  </link>
</robot>
