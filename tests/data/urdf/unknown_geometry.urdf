<?xml version="1.0"?>
<robot name="capsules">
  <link name="a">
    <collision>
      <geometry><capsule radius="0.1" length="0.2"/></geometry>
    </collision>
  </link>
</robot>
