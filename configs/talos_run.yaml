# A slow run (1.05 m/s) of a third-party humanoid: PAL Robotics TALOS from the
# example-robot-data package (robots/talos/robot.yaml), the paper's Table 1 timing.
# Its leg reaches 0.705 m: Froude number v^2/(g l_leg) = 1.05^2/(9.81 * 0.705) = 0.159
# commanded (it runs 1.06 m/s: 0.162; heading peak 4.1 deg, docs/robots.md).
gravity: 9.81            # [m/s^2]
robot: ../robots/talos/robot.yaml  # relative to this file
gait:
  speed: 1.05            # [m/s]
  support_time: 0.18     # T_support [s]
  flight_time: 0.12      # T_flight [s]
  leg_length: 0.521      # l0 [m]
  step_eigenvalue: 0.0   # deadbeat foot placement; the gain is computed
  arm_swing_gain: -0.3   # k_arm (eq. 24): half the paper's; with -0.6 the arms over-turn TALOS's trunk (docs/robots.md)
  step_width: 0.17       # TALOS foot spacing [m]
  swing_height: 0.08     # [m]
pattern:
  ramp_steps: 6
  hold_steps: 30
  start_time: 0.5        # [s]
  sample_rate: 1000      # [Hz]
sim:
  controller: stabilised   # stance force control etc. (README)
