<?xml version="1.0"?>
<!--
  The chair (a backless stool) for the HOAP-1 stand-up task; numbers and
  their reasons: models/hoap1/README.md, section "Chair and seated start".

  Frame ("chair frame", also the world frame of the stand-up task): origin on
  the floor directly below the midpoint of the seat's front edge; x forward
  (the direction the seated robot faces and stands up towards), y left, z up.
  The seat is the top face of the box below: a finite horizontal rectangle
    z = 0.108 m, x in [-0.150, 0.000] m, y in [-0.065, 0.065] m.
  Only that top face is meant to be in contact (a plant implements
  sphere-versus-finite-rectangle contact on it); the chair has no legs or
  back in the model, and it is welded to the ground, so its inertial only
  satisfies URDF tools.

  Seated start posture (default; angles in the HOAP joint convention):
    base_link origin at (-0.087, 0, 0.134) in this frame, trunk upright;
    hip pitch -90 deg (thighs horizontal on the seat), knee 110 deg,
    ankle pitch -20 deg (feet drawn back, soles flat on the floor),
    shoulder pitch +90 deg (arms hanging), every other joint 0.
  Then the thighs' buttock and thigh_back spheres rest on the seat, the
  soles on the floor, and the knee axes are 0.010 m ahead of the front edge.
-->
<robot name="hoap1_chair">
  <link name="chair">
    <inertial>
      <origin xyz="-0.075 0 0.098" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="2.883e-03" ixy="0" ixz="0" iyy="3.817e-03" iyz="0" izz="6.567e-03"/>
    </inertial>
    <collision name="seat">
      <origin xyz="-0.075 0 0.098" rpy="0 0 0"/>
      <geometry><box size="0.150 0.130 0.020"/></geometry>
    </collision>
  </link>
</robot>
