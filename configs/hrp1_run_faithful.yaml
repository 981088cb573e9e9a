# Faithful mode (the paper's own recipe, issue 14) on the Table 1 running pattern:
# eq. 23 PD on the IK references, the landing modification (Fig. 9), the arm swing
# (eq. 24), with physically chosen servo gains, step and sole friction
# (docs/faithful_mode.md, "Second attempt", gives why each value and the numbers).
# It does NOT meet issue 14's acceptance: it falls forward (trunk pitch) at 3.46 s after
# 12 steps, 2 after the target time, at a mean 1.20 m/s; within the issue's rules it
# cannot run on this simulator (docs/faithful_mode.md, "Third attempt").
gravity: 9.81            # [m/s^2]
robot: ../robots/hrp1/robot.yaml  # relative to this file
gait:
  speed: 3.3             # desired running speed ẋ_d [m/s]
  support_time: 0.18     # T_support [s]
  flight_time: 0.12      # T_flight [s]
  leg_length: 0.521      # neutral leg length l0 [m]
  speed_gain: 0.24       # k_ẋ [m/(m/s)] (Table 1)
  arm_swing_gain: -0.6   # k_arm (eq. 24)
  foot_placement: raibert  # eq. 14 as written: neutral point T_support/2
  step_width: 0.2        # lateral distance between the feet [m]
  lateral_step_eigenvalue: 0.0
  swing_height: 0.1      # swing-foot clearance [m]
pattern:
  ramp_steps: 10         # steps from standstill to ẋ_d
  hold_steps: 40         # steps held at ẋ_d
  start_time: 0.5        # [s]
  sample_rate: 1000      # [Hz]
sim:
  controller: paper_pd     # eq. 23
  landing_modification: true
  dt: 0.0005               # [s]: the knee's k_v·Δt/I = 1500·5e-4/0.485 = 1.55 < 2 (explicit PD)
  friction: 1.0
  solver_iterations: 50
  rotor_inertia: true      # gear_ratio^2 x rotor inertia from robots/hrp1/actuators.yaml
  foot_contact:
    spinning_friction: 0.074  # [m]: mean radius of the 0.24 x 0.14 m sole (torsion μ·N·r̄)
  # Stiff, damped servos: a stance leg of k_p/l² = 2e5/0.25² = 3.2e6 N/m under the
  # 117 kg body with damping ratio k_v/l² / (2√(K·m)) = 0.62; the ankles and hip yaw
  # carry no body weight along the leg and keep k_v·Δt/I ≈ 0.7.
  gains:
    hip_roll: {kp: 2.0e+5, kv: 1500.0}
    hip_pitch: {kp: 2.0e+5, kv: 1500.0}
    knee: {kp: 2.0e+5, kv: 1500.0}
    ankle: {kp: 1.0e+5, kv: 200.0}
    hip_yaw: {kp: 5.0e+4, kv: 200.0}
  snapshots: 0
  gif_frames: 0
