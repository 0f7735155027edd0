<?xml version="1.0"?>
<!-- The ROBOTIS OP3 for op3_manager.
     Joints, link frames, masses, CoM offsets and inertias are the OP3 figures (total 3.14747 kg).
     Geometry: our own primitives sized to the links; each foot collides through its
     0.127 x 0.080 m sole box. Limits: the XM430-W350 (4.1 N.m stall torque, 4.82 rad/s no-load
     speed) and realistic joint ranges; the knees bend to 0.8 pi (144 deg) so that the stock
     init pose (knees at 142 deg) lies inside the range.
     Frames: l_sole / r_sole at the centre of each sole, on its under-side; imu_link on the torso.
     The frame-only links carry 10 mg each, so that PyBullet does not give them its default 1 kg. -->
<robot name="robotis_op3">
  <material name="white"><color rgba="0.92 0.92 0.92 1"/></material>
  <material name="grey"><color rgba="0.35 0.35 0.38 1"/></material>
  <material name="dark"><color rgba="0.18 0.18 0.2 1"/></material>
  <link name="body_link">
    <inertial>
      <origin xyz="-0.01501 0.00013 0.06582" rpy="0 0 0"/>
      <mass value="1.34928"/>
      <inertia ixx="0.00340499" ixy="5.72e-06" ixz="-4.256e-05" iyy="0.00296939" iyz="-5.9e-07" izz="0.00317331"/>
    </inertial>
    <visual>
      <origin xyz="-0.012 0 0.06" rpy="0 0 0"/>
      <geometry><box size="0.09 0.1 0.15"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="-0.012 0 0.06" rpy="0 0 0"/>
      <geometry><box size="0.09 0.1 0.15"/></geometry>
    </collision>
  </link>
  <link name="l_hip_yaw_link">
    <inertial>
      <origin xyz="-0.00157 0 -0.00774" rpy="0 0 0"/>
      <mass value="0.01181"/>
      <inertia ixx="1.51e-06" ixy="0" ixz="1e-08" iyy="4.3e-06" iyz="0" izz="4.12e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.012" length="0.02"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="l_hip_roll_link">
    <inertial>
      <origin xyz="0.00388 0.00028 -0.01214" rpy="0 0 0"/>
      <mass value="0.17886"/>
      <inertia ixx="4.661e-05" ixy="-1.01e-06" ixz="-1.31e-06" iyy="0.00012523" iyz="-6e-08" izz="0.00010857"/>
    </inertial>
    <visual>
      <origin xyz="0.005 0 -0.012" rpy="0 0 0"/>
      <geometry><box size="0.045 0.035 0.035"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="l_hip_pitch_link">
    <inertial>
      <origin xyz="0.00059 -0.01901 -0.08408" rpy="0 0 0"/>
      <mass value="0.11543"/>
      <inertia ixx="0.00010499" ixy="-1e-08" ixz="-7.1e-07" iyy="9.613e-05" iyz="3.53e-06" izz="2.493e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.019 -0.058" rpy="0 0 0"/>
      <geometry><box size="0.035 0.045 0.07"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 -0.019 -0.058" rpy="0 0 0"/>
      <geometry><box size="0.035 0.045 0.07"/></geometry>
    </collision>
  </link>
  <link name="l_knee_link">
    <inertial>
      <origin xyz="0 -0.02151 -0.055" rpy="0 0 0"/>
      <mass value="0.04015"/>
      <inertia ixx="3.715e-05" ixy="0" ixz="0" iyy="2.751e-05" iyz="0" izz="1.511e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.019 -0.052" rpy="0 0 0"/>
      <geometry><box size="0.035 0.045 0.065"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 -0.019 -0.052" rpy="0 0 0"/>
      <geometry><box size="0.035 0.045 0.065"/></geometry>
    </collision>
  </link>
  <link name="l_ank_pitch_link">
    <inertial>
      <origin xyz="-0.02022 -0.01872 0.01214" rpy="0 0 0"/>
      <mass value="0.17886"/>
      <inertia ixx="4.661e-05" ixy="-1.01e-06" ixz="1.31e-06" iyy="0.00012523" iyz="6e-08" izz="0.00010857"/>
    </inertial>
    <visual>
      <origin xyz="-0.019 -0.019 0" rpy="0 0 0"/>
      <geometry><box size="0.045 0.035 0.035"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="l_ank_roll_link">
    <inertial>
      <origin xyz="0.02373 0.01037 -0.0276" rpy="0 0 0"/>
      <mass value="0.06934"/>
      <inertia ixx="4.034e-05" ixy="-1.9e-07" ixz="1.2e-07" iyy="7.874e-05" iyz="1.01e-06" izz="0.00011579"/>
    </inertial>
    <visual>
      <origin xyz="0.024 0.0125 -0.0255" rpy="0 0 0"/>
      <geometry><box size="0.127 0.08 0.01"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.024 0.0125 -0.0255" rpy="0 0 0"/>
      <geometry><box size="0.127 0.08 0.01"/></geometry>
    </collision>
  </link>
  <link name="r_hip_yaw_link">
    <inertial>
      <origin xyz="-0.00157 0 -0.00774" rpy="0 0 0"/>
      <mass value="0.01181"/>
      <inertia ixx="1.51e-06" ixy="0" ixz="1e-08" iyy="4.3e-06" iyz="0" izz="4.12e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 -0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.012" length="0.02"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="r_hip_roll_link">
    <inertial>
      <origin xyz="0.00388 -0.00028 -0.01214" rpy="0 0 0"/>
      <mass value="0.17886"/>
      <inertia ixx="4.661e-05" ixy="1.01e-06" ixz="-1.31e-06" iyy="0.00012523" iyz="6e-08" izz="0.00010857"/>
    </inertial>
    <visual>
      <origin xyz="0.005 -0 -0.012" rpy="0 0 0"/>
      <geometry><box size="0.045 0.035 0.035"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="r_hip_pitch_link">
    <inertial>
      <origin xyz="0.00059 0.01901 -0.08408" rpy="0 0 0"/>
      <mass value="0.11543"/>
      <inertia ixx="0.00010499" ixy="1e-08" ixz="-7.1e-07" iyy="9.613e-05" iyz="-3.53e-06" izz="2.493e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0.019 -0.058" rpy="0 0 0"/>
      <geometry><box size="0.035 0.045 0.07"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0.019 -0.058" rpy="0 0 0"/>
      <geometry><box size="0.035 0.045 0.07"/></geometry>
    </collision>
  </link>
  <link name="r_knee_link">
    <inertial>
      <origin xyz="0 0.02151 -0.055" rpy="0 0 0"/>
      <mass value="0.04015"/>
      <inertia ixx="3.715e-05" ixy="0" ixz="0" iyy="2.751e-05" iyz="0" izz="1.511e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0.019 -0.052" rpy="0 0 0"/>
      <geometry><box size="0.035 0.045 0.065"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0.019 -0.052" rpy="0 0 0"/>
      <geometry><box size="0.035 0.045 0.065"/></geometry>
    </collision>
  </link>
  <link name="r_ank_pitch_link">
    <inertial>
      <origin xyz="-0.02022 0.01872 0.01214" rpy="0 0 0"/>
      <mass value="0.17886"/>
      <inertia ixx="4.661e-05" ixy="1.01e-06" ixz="1.31e-06" iyy="0.00012523" iyz="-6e-08" izz="0.00010857"/>
    </inertial>
    <visual>
      <origin xyz="-0.019 0.019 0" rpy="0 0 0"/>
      <geometry><box size="0.045 0.035 0.035"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="r_ank_roll_link">
    <inertial>
      <origin xyz="0.02373 -0.01037 -0.0276" rpy="0 0 0"/>
      <mass value="0.06934"/>
      <inertia ixx="4.034e-05" ixy="1.9e-07" ixz="1.2e-07" iyy="7.874e-05" iyz="-1.01e-06" izz="0.00011579"/>
    </inertial>
    <visual>
      <origin xyz="0.024 -0.0125 -0.0255" rpy="0 0 0"/>
      <geometry><box size="0.127 0.08 0.01"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0.024 -0.0125 -0.0255" rpy="0 0 0"/>
      <geometry><box size="0.127 0.08 0.01"/></geometry>
    </collision>
  </link>
  <link name="l_sho_pitch_link">
    <inertial>
      <origin xyz="0 0.00823 -0.00233" rpy="0 0 0"/>
      <mass value="0.01176"/>
      <inertia ixx="1.65e-06" ixy="0" ixz="0" iyy="3.87e-06" iyz="3.1e-07" izz="3.97e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0.01 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.012" length="0.02"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="l_sho_roll_link">
    <inertial>
      <origin xyz="-0.01844 0.04514 0.00028" rpy="0 0 0"/>
      <mass value="0.17758"/>
      <inertia ixx="0.00022804" ixy="-1e-08" ixz="3e-08" iyy="3.042e-05" iyz="5.9e-07" izz="0.00023474"/>
    </inertial>
    <visual>
      <origin xyz="-0.018 0.05 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.08 0.035"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="-0.018 0.05 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.08 0.035"/></geometry>
    </collision>
  </link>
  <link name="l_el_link">
    <inertial>
      <origin xyz="-0.019 0.07033 0.0038" rpy="0 0 0"/>
      <mass value="0.04127"/>
      <inertia ixx="6.196e-05" ixy="0" ixz="0" iyy="1.231e-05" iyz="-3.72e-06" izz="6.854e-05"/>
    </inertial>
    <visual>
      <origin xyz="-0.019 0.065 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.09 0.03"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="-0.019 0.065 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.09 0.03"/></geometry>
    </collision>
  </link>
  <link name="r_sho_pitch_link">
    <inertial>
      <origin xyz="0 -0.00823 -0.00233" rpy="0 0 0"/>
      <mass value="0.01176"/>
      <inertia ixx="1.65e-06" ixy="0" ixz="0" iyy="3.87e-06" iyz="-3.1e-07" izz="3.97e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.01 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.012" length="0.02"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="r_sho_roll_link">
    <inertial>
      <origin xyz="-0.01844 -0.04514 0.00028" rpy="0 0 0"/>
      <mass value="0.17758"/>
      <inertia ixx="0.00022804" ixy="1e-08" ixz="3e-08" iyy="3.042e-05" iyz="-5.9e-07" izz="0.00023474"/>
    </inertial>
    <visual>
      <origin xyz="-0.018 -0.05 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.08 0.035"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="-0.018 -0.05 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.08 0.035"/></geometry>
    </collision>
  </link>
  <link name="r_el_link">
    <inertial>
      <origin xyz="-0.019 -0.07033 0.0038" rpy="0 0 0"/>
      <mass value="0.04127"/>
      <inertia ixx="6.196e-05" ixy="0" ixz="0" iyy="1.231e-05" iyz="3.72e-06" izz="6.854e-05"/>
    </inertial>
    <visual>
      <origin xyz="-0.019 -0.065 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.09 0.03"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="-0.019 -0.065 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.09 0.03"/></geometry>
    </collision>
  </link>
  <link name="head_pan_link">
    <inertial>
      <origin xyz="0.00233 0 0.00823" rpy="0 0 0"/>
      <mass value="0.01176"/>
      <inertia ixx="3.97e-06" ixy="0" ixz="-3.1e-07" iyy="1.65e-06" iyz="0" izz="3.87e-06"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.012" length="0.02"/></geometry>
      <material name="dark"/>
    </visual>
  </link>
  <link name="head_tilt_link">
    <inertial>
      <origin xyz="0.0023 -0.01863 0.0277" rpy="0 0 0"/>
      <mass value="0.13631"/>
      <inertia ixx="0.00010612" ixy="1.1e-07" ixz="-9.1e-06" iyy="8.721e-05" iyz="8.4e-07" izz="4.529e-05"/>
    </inertial>
    <visual>
      <origin xyz="0.005 -0.019 0.03" rpy="0 0 0"/>
      <geometry><box size="0.07 0.08 0.07"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.005 -0.019 0.03" rpy="0 0 0"/>
      <geometry><box size="0.07 0.08 0.07"/></geometry>
    </collision>
  </link>
  <joint name="l_hip_yaw" type="revolute">
    <parent link="body_link"/>
    <child link="l_hip_yaw_link"/>
    <origin xyz="0 0.035 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.413716694" upper="1.413716694" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="l_hip_roll" type="revolute">
    <parent link="l_hip_yaw_link"/>
    <child link="l_hip_roll_link"/>
    <origin xyz="-0.024 0 -0.0285" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.9424777961" upper="0.9424777961" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="l_hip_pitch" type="revolute">
    <parent link="l_hip_roll_link"/>
    <child link="l_hip_pitch_link"/>
    <origin xyz="0.0241 0.019 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.256637061" upper="1.256637061" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="l_knee" type="revolute">
    <parent link="l_hip_pitch_link"/>
    <child link="l_knee_link"/>
    <origin xyz="0 0 -0.11015" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3141592654" upper="2.513274123" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="l_ank_pitch" type="revolute">
    <parent link="l_knee_link"/>
    <child link="l_ank_pitch_link"/>
    <origin xyz="0 0 -0.11" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.413716694" upper="1.413716694" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="l_ank_roll" type="revolute">
    <parent link="l_ank_pitch_link"/>
    <child link="l_ank_roll_link"/>
    <origin xyz="-0.0241 -0.019 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.413716694" upper="1.413716694" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="r_hip_yaw" type="revolute">
    <parent link="body_link"/>
    <child link="r_hip_yaw_link"/>
    <origin xyz="0 -0.035 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.413716694" upper="1.413716694" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="r_hip_roll" type="revolute">
    <parent link="r_hip_yaw_link"/>
    <child link="r_hip_roll_link"/>
    <origin xyz="-0.024 0 -0.0285" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.9424777961" upper="0.9424777961" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="r_hip_pitch" type="revolute">
    <parent link="r_hip_roll_link"/>
    <child link="r_hip_pitch_link"/>
    <origin xyz="0.0241 -0.019 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.256637061" upper="1.256637061" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="r_knee" type="revolute">
    <parent link="r_hip_pitch_link"/>
    <child link="r_knee_link"/>
    <origin xyz="0 0 -0.11015" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.513274123" upper="0.3141592654" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="r_ank_pitch" type="revolute">
    <parent link="r_knee_link"/>
    <child link="r_ank_pitch_link"/>
    <origin xyz="0 0 -0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.413716694" upper="1.413716694" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="r_ank_roll" type="revolute">
    <parent link="r_ank_pitch_link"/>
    <child link="r_ank_roll_link"/>
    <origin xyz="-0.0241 0.019 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.413716694" upper="1.413716694" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="l_sho_pitch" type="revolute">
    <parent link="body_link"/>
    <child link="l_sho_pitch_link"/>
    <origin xyz="-0.001 0.06 0.111" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.570796327" upper="1.570796327" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="l_sho_roll" type="revolute">
    <parent link="l_sho_pitch_link"/>
    <child link="l_sho_roll_link"/>
    <origin xyz="0.019 0.0285 -0.01" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.9424777961" upper="1.570796327" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="l_el" type="revolute">
    <parent link="l_sho_roll_link"/>
    <child link="l_el_link"/>
    <origin xyz="0 0.0904 -0.0001" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.570796327" upper="1.570796327" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="r_sho_pitch" type="revolute">
    <parent link="body_link"/>
    <child link="r_sho_pitch_link"/>
    <origin xyz="-0.001 -0.06 0.111" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.570796327" upper="1.570796327" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="r_sho_roll" type="revolute">
    <parent link="r_sho_pitch_link"/>
    <child link="r_sho_roll_link"/>
    <origin xyz="0.019 -0.0285 -0.01" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-1.570796327" upper="0.9424777961" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="r_el" type="revolute">
    <parent link="r_sho_roll_link"/>
    <child link="r_el_link"/>
    <origin xyz="0 -0.0904 -0.0001" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.570796327" upper="1.570796327" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="head_pan" type="revolute">
    <parent link="body_link"/>
    <child link="head_pan_link"/>
    <origin xyz="-0.001 0 0.1365" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.570796327" upper="1.570796327" effort="4.1" velocity="4.82"/>
  </joint>
  <joint name="head_tilt" type="revolute">
    <parent link="head_pan_link"/>
    <child link="head_tilt_link"/>
    <origin xyz="0.01 0.019 0.0285" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.570796327" upper="1.570796327" effort="4.1" velocity="4.82"/>
  </joint>
  <link name="l_sole">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1e-05"/><inertia ixx="1e-10" ixy="0" ixz="0" iyy="1e-10" iyz="0" izz="1e-10"/></inertial>
  </link>
  <joint name="l_sole_fixed" type="fixed">
    <parent link="l_ank_roll_link"/>
    <child link="l_sole"/>
    <origin xyz="0.024 0.0125 -0.0305" rpy="0 0 0"/>
  </joint>
  <link name="r_sole">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1e-05"/><inertia ixx="1e-10" ixy="0" ixz="0" iyy="1e-10" iyz="0" izz="1e-10"/></inertial>
  </link>
  <joint name="r_sole_fixed" type="fixed">
    <parent link="r_ank_roll_link"/>
    <child link="r_sole"/>
    <origin xyz="0.024 -0.0125 -0.0305" rpy="0 0 0"/>
  </joint>
  <link name="imu_link">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1e-05"/><inertia ixx="1e-10" ixy="0" ixz="0" iyy="1e-10" iyz="0" izz="1e-10"/></inertial>
  </link>
  <joint name="imu_fixed" type="fixed">
    <parent link="body_link"/>
    <child link="imu_link"/>
    <origin xyz="-0.02 0 0.04" rpy="0 0 0"/>
  </joint>
</robot>
