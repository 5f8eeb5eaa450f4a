<?xml version="1.0"?>
<!-- Malformed on purpose: joints 'knee' and 'ankle' make 'shin' and 'foot' each other's parent (tests/simbody/test_urdf_reader.cpp). -->
<robot name="fixture">
  <link name="base"><inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="shin"><inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="foot"><inertial><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="knee" type="revolute"><parent link="foot"/><child link="shin"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="3" velocity="5"/></joint>
  <joint name="ankle" type="revolute"><parent link="shin"/><child link="foot"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="3" velocity="5"/></joint>
</robot>
