# The OP3 model: joint ids (odd = right, even = left), the init pose and the frames the
# controllers use. The URDF path is relative to the package root.
robot:
  urdf: urdf/op3.urdf
  base_link: body_link
  imu_link: imu_link
  soles: {left: l_sole, right: r_sole}
  # sole rectangle, centred on the sole frame: length (x) and width (y), metres
  sole_size: [0.127, 0.080]
  legs:
    left: [l_hip_yaw, l_hip_roll, l_hip_pitch, l_knee, l_ank_pitch, l_ank_roll]
    right: [r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee, r_ank_pitch, r_ank_roll]
  arms:
    left: [l_sho_pitch, l_sho_roll, l_el]
    right: [r_sho_pitch, r_sho_roll, r_el]
  head: [head_pan, head_tilt]
  joint_ids:
    r_sho_pitch: 1
    l_sho_pitch: 2
    r_sho_roll: 3
    l_sho_roll: 4
    r_el: 5
    l_el: 6
    r_hip_yaw: 7
    l_hip_yaw: 8
    r_hip_roll: 9
    l_hip_roll: 10
    r_hip_pitch: 11
    l_hip_pitch: 12
    r_knee: 13
    l_knee: 14
    r_ank_pitch: 15
    l_ank_pitch: 16
    r_ank_roll: 17
    l_ank_roll: 18
    head_pan: 19
    head_tilt: 20
  # the ROBOTIS init pose (a squat), degrees, reached by the base module
  init_pose_deg:
    r_sho_pitch: 15
    l_sho_pitch: -15
    r_sho_roll: -45
    l_sho_roll: 45
    r_el: 45
    l_el: -45
    r_hip_yaw: 0
    l_hip_yaw: 0
    r_hip_roll: 0
    l_hip_roll: 0
    r_hip_pitch: 70
    l_hip_pitch: -70
    r_knee: -142
    l_knee: 142
    r_ank_pitch: -70
    l_ank_pitch: 70
    r_ank_roll: 0
    l_ank_roll: 0
    head_pan: 0
    head_tilt: -10
