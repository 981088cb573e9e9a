# Walking of a third-party humanoid: iCub (robots/icub/robot.yaml) at 0.44 m/s,
# ZMP preview control on the cart-table model, as configs/hrp1_walk.yaml, with the
# robot's own gains (derived from its joint inertias, or its robot.yaml's) and its
# own sole.
gravity: 9.81              # [m/s^2]
robot: ../robots/icub/robot.yaml  # relative to this file
gait:
  kind: walk
  speed: 0.44              # [m/s]; the walk's mean is 0.427 (docs/robots.md, Walking)
  # One step, double + single support [s]: 0.176 m steps. At 0.5 s (0.2 m steps at
  # 0.4 m/s) the multibody-ZMP correction's CoM asked the rear ankle past its 35 deg
  # pitch stop (t = 2.594 s) and was dropped; the walk fell at 4.37 s.
  step_period: 0.4
  double_support_ratio: 0.2
  step_width: 0.15         # lateral distance between the feet [m]
  swing_height: 0.04       # [m]
  steps: 24                # first and last are half steps
  # Whole-body CoM height [m]: the stance's 0.5259 m at l0 = 0.40 m
  # (`runpattern robot check`) plus 1 mm; the knee and ankle ranges leave a narrow
  # window (with 0.5 s steps: 0.5243 m put a stance ankle pitch 0.2 mrad past its
  # 35 deg stop at 2.55 s, 0.5285 m a leg 0.8 mm out of reach at 13.46 s).
  com_height: 0.527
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
  # No walk_ankle_kv: the stabiliser derives the stance-ankle damping from the inertia
  # the loaded ankle drives, the body's m·h² about it (the former 8 N·m·s/rad came from
  # the light foot's own 0.009-0.026 kg·m², which bounds it only while the foot is free).
  # Stiff stance joints, as configs/hrp1_walk.yaml: eq. 23 carries the weight by its
  # stiffness alone (no gravity feedforward). With the derived gains (knee 175, hip pitch
  # 849 N·m/rad) the standing knee sagged 0.08 rad in 0.4 s under its 16 N·m share of the
  # weight, the trunk pitched back and the robot fell over at 0.675 s, before the walk's
  # start at 2.0 s. At 1e4 N·m/rad that load is 1.6 mrad (3 mrad in single support).
  # The damping is bounded by the light pelvis (hip and torso pitches on a root link of
  # about 0.02 kg·m²): with these, λ_max(dt·M⁻¹·Kv) = 1.06 (bound 2) and
  # λ_max(dt²·M⁻¹·Kp) + 2·λ_max(dt·M⁻¹·Kv) = 3.25 (bound 4).
  gains:
    hip_yaw: {kp: 2000.0, kv: 3.0}
    hip_roll: {kp: 10000.0, kv: 8.0}
    hip_pitch: {kp: 10000.0, kv: 8.0}
    knee: {kp: 10000.0, kv: 8.0}
    ankle_pitch: {kp: 3000.0, kv: 3.0}
    ankle_roll: {kp: 3000.0, kv: 3.0}
  # Trunk attitude feedback on the stance hips (HRP1: 5000 N·m/rad, 500 N·m·s/rad):
  # its damping acts between the pelvis and the thigh, bounded like the hips' own kv.
  walk_attitude_kp: 500.0  # [N·m/rad]
  walk_attitude_kv: 25.0    # [N·m·s/rad]
