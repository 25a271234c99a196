<?xml version="1.0"?>
<robot name="diamond">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="ab" type="fixed">
    <parent link="a"/>
    <child link="b"/>
  </joint>
  <joint name="cb" type="fixed">
    <parent link="c"/>
    <child link="b"/>
  </joint>
  <joint name="ac" type="fixed">
    <parent link="a"/>
    <child link="c"/>
  </joint>
</robot>
