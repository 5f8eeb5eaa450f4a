<?xml version="1.0"?>
<!--
  Fujitsu HOAP-1, 20 DOF (2 x 6 leg joints, 2 x 4 arm joints), for the aegsbfn
  simulations. Every number and its provenance: models/hoap1/README.md.

  Frame: x forward, y left, z up; metres, kilograms, radians. The root link
  base_link is the trunk (pelvis + chest + head), origin at the midpoint of
( the two hip-joint centres, 0.237 m above the floor when standing.
  Zero pose: legs straight and vertical, trunk upright, arms pointing forward
  horizontally (HOAP joint zero); shoulder pitch +pi/2 <?xml version="1.0"?>
<!--
  Fujitsu HOAP-1, 20 DOF (2 x 6 leg joints, 2 hangs the arms down.
  Signs: pitch joints about +y (hip flexion < 0, knee flexion > 0, ankle
  dorsiflexion < 0, elbow flexion < 0); roll joints about +x (positive moves
  the distal segment to the robot's left); yaw joints about +z.
  Masses are the HOAP-1 segment masses (5.885 kg in total) scaled by 1.019 to
  the official 6 kg (total 5.997 kg); inertias are scaled by the same factor.
  Effort limits are the HOAP-3 peak torques (3.0 / 4.5 N m by motor type),
  velocity limits 5 rad/s.
  Collision geometry is spheres only (sole corners, knees, buttocks and backs
  of the thighs, hands, pelvis, back, chest, head), so that every simulator
  sees the same contacts. Frame-only links (no inertial, fixed joint):
  chest_imu, r_sole/l_sole (sole plane directly below the ankle axes) and
  r_fsr_1..4/l_fsr_1..4 (pressure sensors: 1 front-left, 2 front-right,
  3 back-left, 4 back-right, in the foot frame).
-->
<robot name="hoap1">
  <link name="base_link">
    <inertial>
      <origin xyz="-0.027 0 0.114" rpy="0 0 0"/>
      <mass value="2.4124"/>
      <inertia ixx="0.01651" ixy="0" ixz="0" iyy="0.01416" iyz="0" izz="0.005564"/>
    </inertial>
    <collision name="pelvis">
      <origin xyz="-0.025 0 0.010" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
    <collision name="back_low">
      <origin xyz="-0.045 0 0.070" rpy="0 0 0"/>
      <geometry><sphere radius="0.027"/></geometry>
    </collision>
    <collision name="back_high">
      <origin xyz="-0x 4 arm joints), for the aegsbfn
  simulations. Every number and its provenance: models/hoap1/README..md.

  Frame: x forward, y left, z up; metres, kilograms, radians. The root link
  base_lin0