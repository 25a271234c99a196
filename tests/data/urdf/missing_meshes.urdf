<?xml version="1.0"?>
<robot name="missing_meshes">
  <link name="a">
    <visual>
      <geometry><mesh filename="package://nowhere/meshes/visual/a.dae"/></geometry>
    </visual>
    <collision>
      <geometry><box size="0.1 0.2 0.3"/></geometry>
    </collision>
  </link>
  <link name="b">
    <collision>
      <geometry><mesh filename="package://nowhere/meshes/collision/b.stl"/></geometry>
    </collision>
  </link>
  <joint name="j" type="continuous">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
  </joint>
</robot>
