<?xml version="1.0"?>
<!-- A gripper whose right finger mimics the left one: opposite direction, 1 cm apart at zero. -->
<robot name="gripper">
  <link name="palm"/>
  <link name="left"/>
  <link name="right"/>
  <joint name="left_finger" type="prismatic">
    <parent link="palm"/>
    <child link="left"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
  </joint>
  <joint name="right_finger" type="prismatic">
    <parent link="palm"/>
    <child link="right"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.04" upper="0.01" effort="10" velocity="0.1"/>
    <mimic joint="left_finger" multiplier="-1" offset="0.01"/>
  </joint>
</robot>
