# A run of a third-party humanoid: iCub from the icub-models package
# (robots/icub/robot.yaml, 33.1 kg). Its leg reaches 0.435 m (hip-pitch to
# ankle-pitch axis) and its ankle pitch turns only +-35 deg, so the stance leg
# lives in a narrow window: l0 - alpha (mid-support) must keep the flat stance
# foot's ankle within 35 deg, l0 + alpha plus the touchdown offset within reach.
# l0 = 0.40 m (0.92 of the reach; at 0.39 m a stance ankle passes its stop, at
# 0.41 m a leg is 2 mm out of reach; HRP1 runs at 0.521 of 0.72 m). The paper's
# support time scaled by sqrt(0.435 / 0.72) = 0.78 (the pendulum's time scale for
# the shorter leg); flight 0.07 s (alpha = 14 mm; 0.09 s: 17 mm, past the window).
# Speed 0.8 m/s: Froude number v^2/(g l_leg) = 0.8^2/(9.81 * 0.435) = 0.150; with the
# controller's speed_scale below it runs 0.816 m/s (Froude 0.156, docs/robots.md).
# start_time: the start's vertical quintic ends at the first support's lowest
# point with the pendulum's upward acceleration alpha*omega^2; it descends
# monotonically (no rise above l0) only if omega * start_time <= sqrt(20), i.e.
# start_time <= 0.137 s here (omega = 32.7 rad/s). At 0.5 s it first rises 6 cm
# above l0, out of the leg's reach.
gravity: 9.81            # [m/s^2]
robot: ../robots/icub/robot.yaml  # relative to this file
gait:
  speed: 0.8             # [m/s]
  support_time: 0.14     # T_support [s]
  flight_time: 0.07      # T_flight [s]
  leg_length: 0.40       # l0 [m]
  step_eigenvalue: 0.0   # deadbeat foot placement; the gain is computed
  arm_swing_gain: -0.6   # k_arm (eq. 24)
  step_width: 0.15       # iCub foot spacing [m]
  swing_height: 0.05     # [m]
pattern:
  ramp_steps: 10         # the paper's 10: at 6 the speed-up turned the trunk 6.4 deg (at 2.57 s)
  hold_steps: 30
  start_time: 0.13       # [s]
  sample_rate: 1000      # [Hz]
sim:
  controller: stabilised
  stabilised:
    # Eq. 14's steady-state shortfall on this robot: commanded 1.06 x 0.8 m/s (the
    # default factor, HRP1's) it ran 0.771 m/s, Froude 0.139 < 0.14; 1.10 x: 0.801 m/s.
    # What is left of the shortfall: the swing foot still lands about 1 cm ahead of the
    # law's target (docs/robots.md, iCub).
    speed_scale: 1.10
