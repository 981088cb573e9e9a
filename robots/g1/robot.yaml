# Unitree G1 (29 DoF, rev 1.0; 33.3 kg) from the example-robot-data package, its URDF
# unmodified. Written by `runpattern robot init <share>/robots/g1_description/urdf/
# g1_29dof_rev_1_0.urdf --out robots/g1/robot.yaml --leg-length 0.56`; one edit: the
# `actuators:` line (the rotor inertia the URDF does not carry, actuators.yaml).
# Hip pitch-roll-yaw with roll and yaw axes tilted 10 deg (numeric leg IK), four 5 mm
# spheres per foot (sole 0.176 x 0.066 m), l from 0.091 to 0.637 m.
# l0 = 0.56 m: the narrow window the IK allows (docs/robots.md): below 0.56 m the ankle
# pitch passes its -0.873 rad limit in the run (0.55 m: at t = 2.45 s), above it the
# start is out of reach (0.565 m: 0.5 mm at t = 0.27 s). Nominal stance for l0 = 0.56 m:
# CoM 0.6424 m above the soles.
# Check it with `runpattern robot check robots/g1/robot.yaml`.
name: g1
urdf: {package_share: example-robot-data, path: robots/g1_description/urdf/g1_29dof_rev_1_0.urdf}
package_dirs: []
actuators: actuators.yaml
body_frame: pelvis
legs:
  left:
    joints: [left_hip_pitch_joint, left_hip_roll_joint, left_hip_yaw_joint, left_knee_joint, left_ankle_pitch_joint,
      left_ankle_roll_joint]
    sole_frame:
      parent: left_ankle_roll_link
      offset_m: [0.035, 0.0, -0.034669]
      name: left_sole
  right:
    joints: [right_hip_pitch_joint, right_hip_roll_joint, right_hip_yaw_joint, right_knee_joint, right_ankle_pitch_joint,
      right_ankle_roll_joint]
    sole_frame:
      parent: right_ankle_roll_link
      offset_m: [0.035, 0.0, -0.034669]
      name: right_sole
stance: {foot_spacing_m: 0.237013, knee_bend_rad: 0.9930740596555307}
pendulum: {height_offset_m: 0.08241358773284768}
arms:
  left:
    joints: [left_shoulder_pitch_joint, left_shoulder_roll_joint, left_shoulder_yaw_joint, left_elbow_joint,
      left_wrist_roll_joint, left_wrist_pitch_joint, left_wrist_yaw_joint]
    swing_joints: [left_shoulder_pitch_joint, left_elbow_joint]
    wrist_frame: left_wrist_yaw_link
  right:
    joints: [right_shoulder_pitch_joint, right_shoulder_roll_joint, right_shoulder_yaw_joint, right_elbow_joint,
      right_wrist_roll_joint, right_wrist_pitch_joint, right_wrist_yaw_joint]
    swing_joints: [right_shoulder_pitch_joint, right_elbow_joint]
    wrist_frame: right_wrist_yaw_link
