# Walking of a third-party humanoid: TALOS (robots/talos/robot.yaml) at 0.45 m/s,
# ZMP preview control on the cart-table model, as configs/hrp1_walk.yaml, with the
# robot's own gains (derived from its joint inertias, or its robot.yaml's) and its
# own sole. com_height: its nominal stance's CoM height (runpattern robot check).
gravity: 9.81              # [m/s^2]
robot: ../robots/talos/robot.yaml  # relative to this file
gait:
  kind: walk
  speed: 0.45               # [m/s]
  step_period: 0.6         # one step, double + single support [s]
  double_support_ratio: 0.2
  step_width: 0.17         # lateral distance between the feet [m]
  swing_height: 0.05       # [m]
  steps: 24                # first and last are half steps
  com_height: 0.871        # whole-body CoM height [m]
  arm_swing_gain: -0.6     # k_arm (eq. 24)
preview:
  window: 1.6              # [s]
  weight_zmp_error: 1.0    # Qe
  weight_jerk: 1.0e-6      # R
pattern:
  start_time: 2.0          # standing before and after [s]
  sample_rate: 1000        # [Hz]
sim:
  controller: stabilised
  # No walk_ankle_kv: the stabiliser derives the stance-ankle damping from the
  # inertia the loaded ankle drives, the body's m·h² about it (not the light foot's
  # own 0.009-0.026 kg·m², which bounded the former constant to 8 N·m·s/rad):
  # 497 / 280 N·m·s/rad (pitch / roll; ankle kp 3e4 / 1e4 N·m/rad, 90.3 kg,
  # h = 0.764 m) at full load, damping ratio 0.2.
  # Stiff stance joints, as configs/hrp1_walk.yaml, within each joint's discrete
  # bound and the coupled one (`simulate` refuses kv = 200 at hips and knees:
  # lambda_max(dt M^-1 Kv) = 3.3 > 2). With the stabiliser's defaults (heave damping,
  # load sharing) it walks without leaving the ground (docs/robots.md, "Sixth pass").
  gains:
    hip_yaw: {kp: 20000.0, kv: 20.0}
    hip_roll: {kp: 100000.0, kv: 50.0}
    hip_pitch: {kp: 100000.0, kv: 50.0}
    knee: {kp: 100000.0, kv: 50.0}
    ankle_pitch: {kp: 30000.0, kv: 10.0}
    ankle_roll: {kp: 10000.0, kv: 5.0}
  # Trunk attitude feedback on the stance hips (HRP1: 5000 N·m/rad, 500 N·m·s/rad):
  # its damping acts between the pelvis and the thigh, bounded like the hips' own kv.
  walk_attitude_kp: 2000.0  # [N·m/rad]
  walk_attitude_kv: 100.0    # [N·m·s/rad]
