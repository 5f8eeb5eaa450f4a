<?xml version="1.0"?>
<!-- Malformed on purpose: joint 'wheel' is continuous, which the reader does not support (tests/simbody/test_urdf_reader.cpp). -->
<robot name="fixture">
  <link name="base"><inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="rim"><inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="wheel" type="continuous"><parent link="base"/><child link="rim"/><axis xyz="0 1 0"/></joint>
</robot>
