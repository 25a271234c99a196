<?xml version="1.0"?>
<robot name="forest">
  <link name="a"/>
  <link name="b"/>
</robot>
