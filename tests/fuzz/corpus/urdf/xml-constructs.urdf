<?xml version="1.0" encoding="UTF-8" standalone="no"?>
<!-- Every XML construct checkXmlWellFormed accepts, in a valid URDF:
     comments, processing instructions, entities, CDATA, both quotes. -->
<?robot-tool written by hand?>
<robot name="r&amp;d" xmlns:xacro='http://www.ros.org/wiki/xacro'>
  <material name="gr&#xE9;y"><color rgba="0.5 0.5 0.5 1"/></material>
  <link name="base">
    <inertial><mass value='1'/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <link name="arm">
    <inertial><origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="j" type="revolute">
    <parent link="base"/><child link="arm"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="2" velocity="3"/>
  </joint>
  <gazebo><![CDATA[ <plugin> & raw text ]]> &lt;text&gt; <?pi?></gazebo>
</robot>
<!-- after the root -->
