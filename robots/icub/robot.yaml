# iCub (IIT, 33.1 kg, about 1 m tall) from the icub-models package, its URDF unmodified
# (model iCubGazeboV2_7). Its root link faces backward (x back, y to the robot's
# right), so the body frame is the root link turned by pi about z. Hip pitch-roll-yaw,
# ankle pitch-roll, mesh feet, 202 links without <inertial> (sensor and skin frames).
# Started with `runpattern robot init .../iCubGazeboV2_7/model.urdf`, then: the URDF
# found in the installed package, the body rotation, soles on the support
# rectangle's plane under the ankle (the URDF's own l_sole/r_sole x, 2.65 cm behind
# the rectangle's centre: the pattern puts the whole-body CoM over the sole frame,
# and over the rectangle's centre the shank leaned 3.8 cm forward, past what the
# 35 deg ankle pitch allows at the bottom of the stance), the arms held 0.3 rad
# forward, and the stance for l0 = 0.40 m from `runpattern robot check robots/icub/robot.yaml`.
name: icub
urdf: {package_share: iCub, path: robots/iCubGazeboV2_7/model.urdf}
package_dirs: []
body_frame: root_link
body_frame_rotation_rpy_rad: [0.0, 0.0, 3.141592653589793]
legs:
  left:
    joints: [l_hip_pitch, l_hip_roll, l_hip_yaw, l_knee, l_ankle_pitch, l_ankle_roll]
    sole_frame:   # the URDF's l_sole moved onto the support rectangle's plane (and 5 mm inward)
      parent: l_sole
      offset_m: [0.0, 0.005, -0.0102]
      name: left_sole
  right:
    joints: [r_hip_pitch, r_hip_roll, r_hip_yaw, r_knee, r_ankle_pitch, r_ankle_roll]
    sole_frame:
      parent: r_sole
      offset_m: [0.0, -0.005, -0.0102]
      name: right_sole
arms:
  left:
    joints: [l_shoulder_pitch, l_shoulder_roll, l_shoulder_yaw, l_elbow, l_wrist_prosup,
             l_wrist_pitch, l_wrist_yaw]
    swing_joints: [l_shoulder_pitch, l_elbow]
    wrist_frame: l_hand
    nominal_rad: {l_shoulder_pitch: -0.3}  # arms 17 deg forward: the shoulder pitches only 10 deg back
  right:
    joints: [r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow, r_wrist_prosup,
             r_wrist_pitch, r_wrist_yaw]
    swing_joints: [r_shoulder_pitch, r_elbow]
    wrist_frame: r_hand
    nominal_rad: {r_shoulder_pitch: -0.3}  # arms 17 deg forward: the shoulder pitches only 10 deg back
stance: {foot_spacing_m: 0.150261, knee_bend_rad: -0.8142278304148143}
pendulum: {height_offset_m: 0.1259460666368154}  # CoM 0.5259 m above the soles at l0 = 0.40 m
# The stabilised run's swing legs (docs/robots.md, iCub). The rule's gains are scaled
# down to the coupled bound set by the light pelvis (hip and torso pitches on a root link
# of about 0.02 kg·m²: λ_max(dt·M⁻¹·Kv) = 1), and the scaling also took the knee, which
# barely takes part in that mode, from the rule's 100 rad/s, ζ 0.5 to 42.7 rad/s, ζ 0.21
# (kp 175 N·m/rad, kv 1.75 N·m·s/rad on I = 0.096 kg·m²): too soft for a 0.28 s swing
# (1/(ζ·ω_n) = 0.11 s). The swing foot overshot its reference by 2.9 cm, landed 4.6 cm
# ahead of the placement law's target, and the run went 0.632 m/s for 0.771 planned.
# Knee: the rule's own numbers before the scaling, kp = I·(100 rad/s)², kv = 2·0.5·I·100.
# Hip yaw: the swing leg holds its foot along the course against the trunk's yaw; at the
# derived 293 N·m/rad, 2.9 N·m·s/rad (I = 0.053 kg·m²) the first flight turned the trunk
# by 5.3°, with 600 / 6 by 3.7°, with 1000 / 10 (ω_n 137 rad/s, ζ 0.69) by 2.8° (each
# measured with `--set sim.gains.hip_yaw...`, knee as here). The other rule-derived joints
# are then scaled to the coupled bound around these (hip roll 2349 -> 1376, hip pitch
# 849 -> 715 N·m/rad): λ_max(dt·M⁻¹·Kv) = 1.00, λ_max(dt²·M⁻¹·Kp) + 2·λ_max(dt·M⁻¹·Kv) =
# 2.10 (bounds 2 and 4; the hip yaw alone kv·dt/I_eff = 0.67, I_eff = 0.0148 kg·m²).
stabilised_run:
  joint_gains:
    knee: {kp: 1000.0, kv: 10.0}     # [N·m/rad], [N·m·s/rad]
    hip_yaw: {kp: 1000.0, kv: 10.0}  # [N·m/rad], [N·m·s/rad]
