# A run of a third-party humanoid: iCub from the icub-models package
# (robots/icub/robot.yaml, 33.1 kg). Its leg reaches 0.435 m (hip-pitch to
# ankle-pitch axis); l0 = 0.38 m (0.87 of it: its ankle pitch turns only +-35 deg,
# too little for a deeper crouch; HRP1 runs at 0.521 of 0.72 m). The
# paper's timing scaled by sqrt(0.435 / 0.72) = 0.78 (the pendulum's time scale
# for the shorter leg). Speed 0.8 m/s: Froude number v^2/(g l_leg) =
# 0.8^2/(9.81 * 0.435) = 0.150.
gravity: 9.81            # [m/s^2]
robot: ../robots/icub/robot.yaml  # relative to this file
gait:
  speed: 0.8             # [m/s]
  support_time: 0.14     # T_support [s]
  flight_time: 0.09      # T_flight [s]
  leg_length: 0.38       # l0 [m]
  step_eigenvalue: 0.0   # deadbeat foot placement; the gain is computed
  arm_swing_gain: -0.6   # k_arm (eq. 24)
  step_width: 0.15       # iCub foot spacing [m]
  swing_height: 0.05     # [m]
pattern:
  ramp_steps: 6
  hold_steps: 30
  start_time: 0.5        # [s]
  sample_rate: 1000      # [Hz]
sim:
  controller: stabilised
