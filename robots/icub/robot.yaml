# iCub (IIT, 33.1 kg, about 1 m tall) from the icub-models package, its URDF unmodified
# (model iCubGazeboV2_7). Its root link faces backward (x back, y to the robot's
# right), so the body frame is the root link turned by pi about z. Hip pitch-roll-yaw,
# ankle pitch-roll, mesh feet, 202 links without <inertial> (sensor and skin frames).
# Started with `runpattern robot init .../iCubGazeboV2_7/model.urdf`, then: the URDF
# found in the installed package, the body rotation, soles at the centre of the
# support rectangle of the URDF's own sole links, the
# stance for l0 = 0.38 m from `runpattern robot check robots/icub/robot.yaml`.
name: icub
urdf: {package_share: iCub, path: robots/iCubGazeboV2_7/model.urdf}
package_dirs: []
body_frame: root_link
body_frame_rotation_rpy_rad: [0.0, 0.0, 3.141592653589793]
legs:
  left:
    joints: [l_hip_pitch, l_hip_roll, l_hip_yaw, l_knee, l_ankle_pitch, l_ankle_roll]
    sole_frame:   # the URDF's l_sole moved to the support rectangle's centre, on its plane
      parent: l_sole
      offset_m: [0.0265, 0.005, -0.0102]
      name: left_sole
  right:
    joints: [r_hip_pitch, r_hip_roll, r_hip_yaw, r_knee, r_ankle_pitch, r_ankle_roll]
    sole_frame:
      parent: r_sole
      offset_m: [0.0265, -0.005, -0.0102]
      name: right_sole
arms:
  left:
    joints: [l_shoulder_pitch, l_shoulder_roll, l_shoulder_yaw, l_elbow, l_wrist_prosup,
             l_wrist_pitch, l_wrist_yaw]
    swing_joints: [l_shoulder_pitch, l_elbow]
    wrist_frame: l_hand
  right:
    joints: [r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow, r_wrist_prosup,
             r_wrist_pitch, r_wrist_yaw]
    swing_joints: [r_shoulder_pitch, r_elbow]
    wrist_frame: r_hand
stance: {foot_spacing_m: 0.150261, knee_bend_rad: -1.0238259618583228}
pendulum: {height_offset_m: 0.12788167418862295}  # CoM 0.5079 m above the soles at l0 = 0.38 m
