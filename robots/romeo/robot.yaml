# Romeo (Aldebaran/SoftBank, 40.55 kg as simulated, 1.40 m tall) from the
# example-robot-data package, its URDF unmodified (romeo.urdf). Hip yaw-roll-pitch
# (closed-form leg IK), ankle pitch-roll, box feet 0.179 x 0.083 m; the root base_link
# and 24 finger links have <inertial> mass 0 (loaded at 1 g each, docs/robots.md).
# Started with `runpattern robot init .../romeo_description/urdf/romeo.urdf
# --leg-length 0.56`, then one edit: the soles moved back (below). Its ankle pitch
# turns only to -0.524 rad (-30 deg) and its leg reaches 0.610 m, so the running stance
# lives in a narrow l0 window (`runpattern robot check`: 0.567-0.591 m for a start that
# does not rise, on the init's soles).
# - Sole frames 20 mm behind the ankle (x -0.020 m; init put them at the support
#   rectangle's centre, 23.2 mm ahead of it). The pattern puts the whole-body CoM over
#   the sole frame; moved back, the ankle sits 43 mm further ahead of the hip, the
#   shank leans back and the stance ankle bends less. With configs/romeo_run.yaml
#   (`runpattern solve`): at the rectangle's centre no l0 solved (0.560-0.566 m:
#   LAnklePitch -0.5236 to -0.5250 rad past -0.5236 at t = 0.13-0.99 s; 0.570-0.578 m:
#   a leg 10 um - 0.2 mm out of reach); under the ankle (x 0) 0.566 m still put the
#   ankle 0.1 mrad past; at -0.020 m l0 0.556-0.562 m solve (0.554 m: the ankle
#   0.3 mrad past at 2.66 s); at -0.030 m 0.556 m solves, 0.566 m is out of reach.
#   The CoM then stands 43 mm behind the rectangle's centre, 47 mm inside its heel.
# - The stance for l0 = 0.56 m (init's --leg-length), the middle of that window.
name: romeo
urdf: {package_share: example-robot-data, path: robots/romeo_description/urdf/romeo.urdf}
package_dirs: []
body_frame: base_link
legs:
  left:
    joints: [LHipYaw, LHipRoll, LHipPitch, LKneePitch, LAnklePitch, LAnkleRoll]
    sole_frame:   # init's offset [0.023191, 0.007739, -0.067144], x moved 43.2 mm back
      parent: l_ankle
      offset_m: [-0.020, 0.007739, -0.067144]
      name: left_sole
  right:
    joints: [RHipYaw, RHipRoll, RHipPitch, RKneePitch, RAnklePitch, RAnkleRoll]
    sole_frame:
      parent: r_ankle
      offset_m: [-0.020, -0.007739, -0.067144]
      name: right_sole
stance: {foot_spacing_m: 0.207478, knee_bend_rad: 0.8164588321795003}
pendulum: {height_offset_m: 0.08566408976395601}  # CoM 0.6457 m above the soles at l0 = 0.56 m
arms:
  left:
    joints: [LShoulderPitch, LShoulderYaw, LElbowRoll, LElbowYaw, LWristRoll, LWristYaw, LWristPitch]
    swing_joints: [LShoulderPitch]
    wrist_frame: l_wrist
    nominal_rad: {LShoulderPitch: 1.644237}  # init's: the arms hang (they point forward at zero)
  right:
    joints: [RShoulderPitch, RShoulderYaw, RElbowRoll, RElbowYaw, RWristRoll, RWristYaw, RWristPitch]
    swing_joints: [RShoulderPitch]
    wrist_frame: r_wrist
    nominal_rad: {RShoulderPitch: 1.644237}
# The stabilised run's swing hip yaw (docs/robots.md, Romeo). The swing leg holds its
# foot along the course against the trunk's yaw. On configs/romeo_run.yaml the heading
# peaks in the first flight: 4.79 deg at the derived 1224 N·m/rad, 12.2 N·m·s/rad
# (I = 0.138 kg·m², ω_n 94 rad/s; 5.13 deg with a 0.17 s start, 5.23 deg at step width
# 0.12 m), 4.46 deg at 600 / 6 (ω_n 66 rad/s, ζ 0.55; 4.88 deg with the 0.17 s start).
# At step width 0.12 m: 3000 / 30 7.0 deg, 600 / 6 6.6, and 300 / 3 yawed ±15 deg from 5 s.
stabilised_run:
  joint_gains:
    hip_yaw: {kp: 600.0, kv: 6.0}  # [N·m/rad], [N·m·s/rad]
