<?xml version="1.0"?>
<robot name="broken">
  <link name="a">
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <link name="b"
</robot>
