# configs/hrp1_hop.yaml (the paper's Figure 8 setting: the Table 1 pattern at zero
# speed) in the faithful recipe of configs/hrp1_run_faithful.yaml: stiff, damped
# servos at a 0.5 ms step and the sole's torsional friction (docs/faithful_mode.md,
# "Second attempt"). It hops the whole pattern (8 hops after the start) without a
# fall; after 3.3 s the pattern ends standing on one leg, which open loop tips over.
gravity: 9.81            # [m/s^2]
robot: ../robots/hrp1/robot.yaml
gait:
  speed: 0.0             # hopping in place [m/s]
  support_time: 0.18     # T_support [s]
  flight_time: 0.12      # T_flight [s]
  leg_length: 0.521      # l0 [m]
  speed_gain: 0.24       # k_ẋ [m/(m/s)]
  arm_swing_gain: -0.6   # k_arm (eq. 24)
pattern:
  ramp_steps: 1
  hold_steps: 8
sim:
  controller: paper_pd   # the paper's eq. 23
  landing_modification: true
  dt: 0.0005             # [s]
  foot_contact:
    spinning_friction: 0.074  # [m]
  gains:
    hip_roll: {kp: 2.0e+5, kv: 1500.0}
    hip_pitch: {kp: 2.0e+5, kv: 1500.0}
    knee: {kp: 2.0e+5, kv: 1500.0}
    ankle: {kp: 1.0e+5, kv: 200.0}
    hip_yaw: {kp: 5.0e+4, kv: 200.0}
  duration: 3.3          # [s]: the pattern's last hop
  snapshots: 4
  gif_frames: 0
