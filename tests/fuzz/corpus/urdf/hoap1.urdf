<?xml version="1.0"?>
<!--
  Fujitsu HOAP-1, 20 DOF (2 x 6 leg joints, 2 x 4 arm joints), for the aegsbfn
  simulations. Every number and its provenance: models/hoap1/README.md.

  Frame: x forward, y left, z up; metres, kilograms, radians. The root link
  base_link is the trunk (pelvis + chest + head), origin at the midpoint of
  the two hip-joint centres, 0.237 m above the floor when standing.
  Zero pose: legs straight and vertical, trunk upright, arms pointing forward
  horizontally (HOAP joint zero); shoulder pitch +pi/2 hangs the arms down.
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
      <origin xyz="-0.045 0 0.160" rpy="0 0 0"/>
      <geometry><sphere radius="0.027"/></geometry>
    </collision>
    <collision name="chest">
      <origin xyz="0.000 0 0.130" rpy="0 0 0"/>
      <geometry><sphere radius="0.020"/></geometry>
    </collision>
    <collision name="head">
      <origin xyz="0.000 0 0.2125" rpy="0 0 0"/>
      <geometry><sphere radius="0.0305"/></geometry>
    </collision>
  </link>
  <link name="chest_imu"/>
  <joint name="chest_imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="chest_imu"/>
    <origin xyz="-0.027 0 0.114" rpy="0 0 0"/>
  </joint>
  <!-- right leg: hip yaw (z) -> hip roll (x) -> hip pitch (y) -> knee (y) -> ankle pitch (y) -> ankle roll (x) -->
  <link name="r_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.054415"/>
      <inertia ixx="5.503e-05" ixy="0" ixz="0" iyy="3.974e-05" iyz="0" izz="2.751e-05"/>
    </inertial>
  </link>
  <link name="r_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.19473"/>
      <inertia ixx="6.420e-05" ixy="0" ixz="0" iyy="5.401e-05" iyz="0" izz="5.095e-05"/>
    </inertial>
  </link>
  <link name="r_thigh_link">
    <inertial>
      <origin xyz="0.0065 0 -0.0730" rpy="0 0 0"/>
      <mass value="0.48148"/>
      <inertia ixx="6.216e-04" ixy="0" ixz="0" iyy="5.706e-04" iyz="0" izz="2.649e-04"/>
    </inertial>
    <collision name="r_buttock">
      <origin xyz="-0.016 0 -0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.010"/></geometry>
    </collision>
    <collision name="r_thigh_back">
      <origin xyz="-0.016 0 -0.070" rpy="0 0 0"/>
      <geometry><sphere radius="0.010"/></geometry>
    </collision>
  </link>
  <link name="r_shank_link">
    <inertial>
      <origin xyz="0.0106 0 -0.0426" rpy="0 0 0"/>
      <mass value="0.29143"/>
      <inertia ixx="3.393e-04" ixy="0" ixz="0" iyy="3.159e-04" iyz="0" izz="1.702e-04"/>
    </inertial>
    <collision name="r_knee_cap">
      <origin xyz="0.012 0 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.016"/></geometry>
    </collision>
  </link>
  <link name="r_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02038"/>
      <inertia ixx="5.095e-06" ixy="0" ixz="0" iyy="5.095e-06" iyz="0" izz="5.095e-06"/>
    </inertial>
  </link>
  <link name="r_foot_link">
    <inertial>
      <origin xyz="-0.0031 0 -0.0084" rpy="0 0 0"/>
      <mass value="0.30672"/>
      <inertia ixx="1.590e-04" ixy="0" ixz="0" iyy="2.894e-04" iyz="0" izz="3.607e-04"/>
    </inertial>
    <collision name="r_sole_front_left">
      <origin xyz="0.0575 0.0325 -0.035" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <collision name="r_sole_front_right">
      <origin xyz="0.0575 -0.0325 -0.035" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <collision name="r_sole_back_left">
      <origin xyz="-0.0375 0.0325 -0.035" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <collision name="r_sole_back_right">
      <origin xyz="-0.0375 -0.0325 -0.035" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
  </link>
  <link name="r_sole"/>
  <link name="r_fsr_1"/>
  <link name="r_fsr_2"/>
  <link name="r_fsr_3"/>
  <link name="r_fsr_4"/>
  <joint name="r_hip_yaw" type="revolute">
    <parent link="base_link"/>
    <child link="r_hip_yaw_link"/>
    <origin xyz="0 -0.039 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.570796" upper="0.523599" effort="3.0" velocity="5.0"/>
  </joint>
  <joint name="r_hip_roll" type="revolute">
    <parent link="r_hip_yaw_link"/>
    <child link="r_hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.523599" upper="0.349066" effort="4.5" velocity="5.0"/>
  </joint>
  <joint name="r_hip_pitch" type="revolute">
    <parent link="r_hip_roll_link"/>
    <child link="r_thigh_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.007129" upper="1.221730" effort="3.0" velocity="5.0"/>
  </joint>
  <joint name="r_knee" type="revolute">
    <parent link="r_thigh_link"/>
    <child link="r_shank_link"/>
    <origin xyz="0 0 -0.097" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.094395" effort="4.5" velocity="5.0"/>
  </joint>
  <joint name="r_ankle_pitch" type="revolute">
    <parent link="r_shank_link"/>
    <child link="r_ankle_link"/>
    <origin xyz="0 0 -0.100" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.047198" upper="1.047198" effort="4.5" velocity="5.0"/>
  </joint>
  <joint name="r_ankle_roll" type="revolute">
    <parent link="r_ankle_link"/>
    <child link="r_foot_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.314159" upper="0.314159" effort="3.0" velocity="5.0"/>
  </joint>
  <joint name="r_sole_joint" type="fixed">
    <parent link="r_foot_link"/>
    <child link="r_sole"/>
    <origin xyz="0 0 -0.040" rpy="0 0 0"/>
  </joint>
  <joint name="r_fsr_1_joint" type="fixed">
    <parent link="r_foot_link"/>
    <child link="r_fsr_1"/>
    <origin xyz="0.045 0.0195 -0.040" rpy="0 0 0"/>
  </joint>
  <joint name="r_fsr_2_joint" type="fixed">
    <parent link="r_foot_link"/>
    <child link="r_fsr_2"/>
    <origin xyz="0.045 -0.0195 -0.040" rpy="0 0 0"/>
  </joint>
  <joint name="r_fsr_3_joint" type="fixed">
    <parent link="r_foot_link"/>
    <child link="r_fsr_3"/>
    <origin xyz="-0.025 0.0195 -0.040" rpy="0 0 0"/>
  </joint>
  <joint name="r_fsr_4_joint" type="fixed">
    <parent link="r_foot_link"/>
    <child link="r_fsr_4"/>
    <origin xyz="-0.025 -0.0195 -0.040" rpy="0 0 0"/>
  </joint>
  <!-- right arm: shoulder pitch (y) -> shoulder roll (z in the zero pose = x with the arm hanging) -> upper-arm yaw (along the arm) -> elbow (y) -->
  <link name="r_shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.10496"/>
      <inertia ixx="3.668e-05" ixy="0" ixz="0" iyy="3.363e-05" iyz="0" izz="4.382e-05"/>
    </inertial>
  </link>
  <link name="r_shoulder_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.11718"/>
      <inertia ixx="8.356e-05" ixy="0" ixz="0" iyy="4.789e-05" iyz="0" izz="9.477e-05"/>
    </inertial>
  </link>
  <link name="r_upper_arm_link">
    <inertial>
      <origin xyz="0.104 0 0" rpy="0 0 0"/>
      <mass value="0.097824"/>
      <inertia ixx="2.446e-05" ixy="0" ixz="0" iyy="1.223e-04" iyz="0" izz="1.223e-04"/>
    </inertial>
  </link>
  <link name="r_forearm_link">
    <inertial>
      <origin xyz="0.023 0 0" rpy="0 0 0"/>
      <mass value="0.1233"/>
      <inertia ixx="2.751e-05" ixy="0" ixz="0" iyy="8.356e-05" iyz="0" izz="7.541e-05"/>
    </inertial>
    <collision name="r_hand">
      <origin xyz="0.072 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
  </link>
  <joint name="r_shoulder_pitch" type="revolute">
    <parent link="base_link"/>
    <child link="r_shoulder_pitch_link"/>
    <origin xyz="0 -0.09 0.150" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.570796" upper="2.617994" effort="3.0" velocity="5.0"/>
  </joint>
  <joint name="r_shoulder_roll" type="revolute">
    <parent link="r_shoulder_pitch_link"/>
    <child link="r_shoulder_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.658063" upper="0" effort="3.0" velocity="5.0"/>
  </joint>
  <joint name="r_upper_arm_yaw" type="revolute">
    <parent link="r_shoulder_roll_link"/>
    <child link="r_upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.570796" upper="1.570796" effort="3.0" velocity="5.0"/>
  </joint>
  <joint name="r_elbow" type="revolute">
    <parent link="r_upper_arm_link"/>
    <child link="r_forearm_link"/>
    <origin xyz="0.115 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.570796" upper="0.017453" effort="3.0" velocity="5.0"/>
  </joint>
  <!-- left leg: hip yaw (z) -> hip roll (x) -> hip pitch (y) -> knee (y) -> ankle pitch (y) -> ankle roll (x) -->
  <link name="l_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.054415"/>
      <inertia ixx="5.503e-05" ixy="0" ixz="0" iyy="3.974e-05" iyz="0" izz="2.751e-05"/>
    </inertial>
  </link>
  <link name="l_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.19473"/>
      <inertia ixx="6.420e-05" ixy="0" ixz="0" iyy="5.401e-05" iyz="0" izz="5.095e-05"/>
    </inertial>
  </link>
  <link name="l_thigh_link">
    <inertial>
      <origin xyz="0.0065 0 -0.0730" rpy="0 0 0"/>
      <mass value="0.48148"/>
      <inertia ixx="6.216e-04" ixy="0" ixz="0" iyy="5.706e-04" iyz="0" izz="2.649e-04"/>
    </inertial>
    <collision name="l_buttock">
      <origin xyz="-0.016 0 -0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.010"/></geometry>
    </collision>
    <collision name="l_thigh_back">
      <origin xyz="-0.016 0 -0.070" rpy="0 0 0"/>
      <geometry><sphere radius="0.010"/></geometry>
    </collision>
  </link>
  <link name="l_shank_link">
    <inertial>
      <origin xyz="0.0106 0 -0.0426" rpy="0 0 0"/>
      <mass value="0.29143"/>
      <inertia ixx="3.393e-04" ixy="0" ixz="0" iyy="3.159e-04" iyz="0" izz="1.702e-04"/>
    </inertial>
    <collision name="l_knee_cap">
      <origin xyz="0.012 0 -0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.016"/></geometry>
    </collision>
  </link>
  <link name="l_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02038"/>
      <inertia ixx="5.095e-06" ixy="0" ixz="0" iyy="5.095e-06" iyz="0" izz="5.095e-06"/>
    </inertial>
  </link>
  <link name="l_foot_link">
    <inertial>
      <origin xyz="-0.0031 0 -0.0084" rpy="0 0 0"/>
      <mass value="0.30672"/>
      <inertia ixx="1.590e-04" ixy="0" ixz="0" iyy="2.894e-04" iyz="0" izz="3.607e-04"/>
    </inertial>
    <collision name="l_sole_front_left">
      <origin xyz="0.0575 0.0325 -0.035" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <collision name="l_sole_front_right">
      <origin xyz="0.0575 -0.0325 -0.035" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <collision name="l_sole_back_left">
      <origin xyz="-0.0375 0.0325 -0.035" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <collision name="l_sole_back_right">
      <origin xyz="-0.0375 -0.0325 -0.035" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
  </link>
  <link name="l_sole"/>
  <link name="l_fsr_1"/>
  <link name="l_fsr_2"/>
  <link name="l_fsr_3"/>
  <link name="l_fsr_4"/>
  <joint name="l_hip_yaw" type="revolute">
    <parent link="base_link"/>
    <child link="l_hip_yaw_link"/>
    <origin xyz="0 0.039 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.523599" upper="1.570796" effort="3.0" velocity="5.0"/>
  </joint>
  <joint name="l_hip_roll" type="revolute">
    <parent link="l_hip_yaw_link"/>
    <child link="l_hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.349066" upper="0.523599" effort="4.5" velocity="5.0"/>
  </joint>
  <joint name="l_hip_pitch" type="revolute">
    <parent link="l_hip_roll_link"/>
    <child link="l_thigh_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.007129" upper="1.221730" effort="3.0" velocity="5.0"/>
  </joint>
  <joint name="l_knee" type="revolute">
    <parent link="l_thigh_link"/>
    <child link="l_shank_link"/>
    <origin xyz="0 0 -0.097" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.094395" effort="4.5" velocity="5.0"/>
  </joint>
  <joint name="l_ankle_pitch" type="revolute">
    <parent link="l_shank_link"/>
    <child link="l_ankle_link"/>
    <origin xyz="0 0 -0.100" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.047198" upper="1.047198" effort="4.5" velocity="5.0"/>
  </joint>
  <joint name="l_ankle_roll" type="revolute">
    <parent link="l_ankle_link"/>
    <child link="l_foot_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.314159" upper="0.314159" effort="3.0" velocity="5.0"/>
  </joint>
  <joint name="l_sole_joint" type="fixed">
    <parent link="l_foot_link"/>
    <child link="l_sole"/>
    <origin xyz="0 0 -0.040" rpy="0 0 0"/>
  </joint>
  <joint name="l_fsr_1_joint" type="fixed">
    <parent link="l_foot_link"/>
    <child link="l_fsr_1"/>
    <origin xyz="0.045 0.0195 -0.040" rpy="0 0 0"/>
  </joint>
  <joint name="l_fsr_2_joint" type="fixed">
    <parent link="l_foot_link"/>
    <child link="l_fsr_2"/>
    <origin xyz="0.045 -0.0195 -0.040" rpy="0 0 0"/>
  </joint>
  <joint name="l_fsr_3_joint" type="fixed">
    <parent link="l_foot_link"/>
    <child link="l_fsr_3"/>
    <origin xyz="-0.025 0.0195 -0.040" rpy="0 0 0"/>
  </joint>
  <joint name="l_fsr_4_joint" type="fixed">
    <parent link="l_foot_link"/>
    <child link="l_fsr_4"/>
    <origin xyz="-0.025 -0.0195 -0.040" rpy="0 0 0"/>
  </joint>
  <!-- left arm: shoulder pitch (y) -> shoulder roll (z in the zero pose = x with the arm hanging) -> upper-arm yaw (along the arm) -> elbow (y) -->
  <link name="l_shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.10496"/>
      <inertia ixx="3.668e-05" ixy="0" ixz="0" iyy="3.363e-05" iyz="0" izz="4.382e-05"/>
    </inertial>
  </link>
  <link name="l_shoulder_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.11718"/>
      <inertia ixx="8.356e-05" ixy="0" ixz="0" iyy="4.789e-05" iyz="0" izz="9.477e-05"/>
    </inertial>
  </link>
  <link name="l_upper_arm_link">
    <inertial>
      <origin xyz="0.104 0 0" rpy="0 0 0"/>
      <mass value="0.097824"/>
      <inertia ixx="2.446e-05" ixy="0" ixz="0" iyy="1.223e-04" iyz="0" izz="1.223e-04"/>
    </inertial>
  </link>
  <link name="l_forearm_link">
    <inertial>
      <origin xyz="0.023 0 0" rpy="0 0 0"/>
      <mass value="0.1233"/>
      <inertia ixx="2.751e-05" ixy="0" ixz="0" iyy="8.356e-05" iyz="0" izz="7.541e-05"/>
    </inertial>
    <collision name="l_hand">
      <origin xyz="0.072 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
  </link>
  <joint name="l_shoulder_pitch" type="revolute">
    <parent link="base_link"/>
    <child link="l_shoulder_pitch_link"/>
    <origin xyz="0 0.09 0.150" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.570796" upper="2.617994" effort="3.0" velocity="5.0"/>
  </joint>
  <joint name="l_shoulder_roll" type="revolute">
    <parent link="l_shoulder_pitch_link"/>
    <child link="l_shoulder_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.658063" effort="3.0" velocity="5.0"/>
  </joint>
  <joint name="l_upper_arm_yaw" type="revolute">
    <parent link="l_shoulder_roll_link"/>
    <child link="l_upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.570796" upper="1.570796" effort="3.0" velocity="5.0"/>
  </joint>
  <joint name="l_elbow" type="revolute">
    <parent link="l_upper_arm_link"/>
    <child link="l_forearm_link"/>
    <origin xyz="0.115 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.570796" upper="0.017453" effort="3.0" velocity="5.0"/>
  </joint>
</robot>
