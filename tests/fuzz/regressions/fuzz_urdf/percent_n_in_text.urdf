<?xml version="1.0"?>
<robot name="two">
  <link name="base"><inertial><origin xyz="0<safetx_co%ntroller soft_lower_limit="x="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.2"/></geometry></collision></link>
  <link name="arm"><visual><origin xyz="0 0 0.2" rpy="0 1.57 0"/><geometry><cylinder radius="0.02" length="0.4"/></geometry></visual></link>
  <link name="hand"><collision><geometry><sphere radius="0.03"/></geometry></collision><visual><geometry><mesh filename="package://x/hand.stl" scale="1 1 1"/></geometry></visual></link>
  <link name="finger"/>
  <link name="tool_frame"/>
  <joint name="shoulder" type="revouetl"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.2"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="1"/><safety_‘‹roller soft_lower_limit="-1.4" soft_upper_limit="1.4" k_velocity="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="arm"/><child link="hand"/><origin xyz="0 0 0.4" rpy="0.1E 0 0"/><axis xyz="0 0 1"/><limit lower="0" upper="0.1" effort="10" velocity="0.1"/></joint>
  <joint name="finger_joint" type="continuous"><parent link="hand"/><chilorigin xyz="0.05 0 0"/></joint>
</robot>
