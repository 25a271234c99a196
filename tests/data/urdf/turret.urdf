<?xml version="1.0"?>
<!-- A turret arm for the reduced-coordinate tests: a turn about z limited to +-5.2 rad (+-298 deg,
     wider than a turn, as an IRB5400's or KUKA's wrist), a 0.4 m arm lifted about y, and a
     two-finger gripper whose second finger mimics the first (opposite way, a 5 mm gap between them). The
     first finger has no inertial: its mass is guessed (a warning). -->
<robot name="turret">
  <link name="base">
    <inertial><mass value="5"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <collision><origin xyz="0 0 0.05"/><geometry><box size="0.2 0.2 0.1"/></geometry></collision>
  </link>
  <link name="turret">
    <inertial><origin xyz="0 0 0.05"/><mass value="2"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/></inertial>
    <collision><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></collision>
  </link>
  <link name="arm">
    <inertial><origin xyz="0.2 0 0"/><mass value="1.5"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <collision><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.05 0.05"/></geometry></collision>
  </link>
  <link name="finger_a">
    <collision><origin xyz="0.03 0 0"/><geometry><box size="0.06 0.01 0.02"/></geometry></collision>
  </link>
  <link name="finger_b">
    <inertial><origin xyz="0.03 0 0"/><mass value="0.05"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="2e-5"/></inertial>
    <collision><origin xyz="0.03 0 0"/><geometry><box size="0.06 0.01 0.02"/></geometry></collision>
  </link>
  <link name="tool"/>
  <joint name="turn" type="revolute">
    <parent link="base"/><child link="turret"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-5.2" upper="5.2" effort="100" velocity="2"/>
  </joint>
  <joint name="lift" type="revolute">
    <parent link="turret"/><child link="arm"/>
    <origin xyz="0 0 0.12"/><axis xyz="0 -1 0"/>
    <limit lower="-0.3" upper="1.4" effort="100" velocity="2"/>
  </joint>
  <joint name="finger_a_joint" type="prismatic">
    <parent link="arm"/><child link="finger_a"/>
    <origin xyz="0.4 0.0075 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.03" effort="10" velocity="0.1"/>
  </joint>
  <joint name="finger_b_joint" type="prismatic">
    <parent link="arm"/><child link="finger_b"/>
    <origin xyz="0.4 -0.0075 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.03" upper="0" effort="10" velocity="0.1"/>
    <mimic joint="finger_a_joint" multiplier="-1" offset="0"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="arm"/><child link="tool"/>
    <origin xyz="0.46 0 0"/>
  </joint>
</robot>
