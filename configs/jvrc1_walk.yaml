# Walking of a third-party humanoid: JVRC-1 (robots/jvrc1/robot.yaml) at 0.45 m/s,
# ZMP preview control on the cart-table model, as configs/hrp1_walk.yaml, with the
# robot's own gains (derived from its joint inertias, or its robot.yaml's) and its
# own sole. com_height: its nominal stance's CoM height (runpattern robot check).
gravity: 9.81              # [m/s^2]
robot: ../robots/jvrc1/robot.yaml  # relative to this file
gait:
  kind: walk
  speed: 0.45               # [m/s]
  step_period: 0.6         # one step, double + single support [s]
  double_support_ratio: 0.2
  step_width: 0.192         # lateral distance between the feet [m]
  swing_height: 0.05       # [m]
  steps: 24                # first and last are half steps
  com_height: 0.7103        # whole-body CoM height [m]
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
  # 26 N·m·s/rad (ankle kp 558 N·m/rad, 62.4 kg, h = 0.603 m) at full load,
  # damping ratio 0.2.
  # Trunk attitude feedback on the stance hips. No walk_attitude_kp: JVRC-1's
  # derived ankle stiffness (558 N·m/rad) barely exceeds the body's toppling
  # m·g·h = 369 N·m/rad, so the body over a loaded foot rocks at 2.9 rad/s, slower
  # than the step; the stabiliser derives the attitude stiffness that, with the
  # ankle's, makes it rock at 20 rad/s: m·h²·ω² + m·g·h − k_ankle = 62.4·0.6026²·400
  # + 369 − 558 = 8873 N·m/rad (roll and pitch). Its damping acts between the light
  # pelvis and the thigh, bounded like the hips' own kv (200 falls at 0.5 s).
  walk_attitude_kv: 50.0    # [N·m·s/rad]
  # Torsional friction of the sole from its size, as the faithful recipe does for
  # HRP1 (0.074 m for 0.24 x 0.14 m): the mean distance of JVRC-1's 0.199 x 0.084 m
  # sole from its centre, 0.057 m (pybullet's box contact gives almost none, and the
  # stance foot pivoted: peak heading 30.2 -> 18.9 deg with the heave damping).
  foot_contact:
    spinning_friction: 0.057  # [m]
