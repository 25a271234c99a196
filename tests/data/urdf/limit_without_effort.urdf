<?xml version="1.0"?>
<robot name="no_effort">
  <link name="a"/>
  <link name="b"/>
  <joint name="hinge" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <limit lower="-1" upper="1"/>
  </joint>
</robot>
