# A run of a third-party humanoid nobody tuned for: Romeo from the example-robot-data
# package (robots/romeo/robot.yaml, 40.55 kg). Its leg reaches l_leg = 0.610 m
# (hip-pitch to ankle-pitch axis, `runpattern robot check`): the paper's timing
# x sqrt(0.610 / 0.72) = 0.920, speed for Froude v^2/(g l_leg) = 0.15:
# sqrt(0.15 * 9.81 * 0.610) = 0.95 m/s (it runs 0.98 m/s, Froude 0.16, docs/robots.md).
# Its ankle pitch turns only 30 deg: l0 = 0.56 m is the IK's window with the soles
# moved back (robots/romeo/robot.yaml; `runpattern solve` 0.556-0.562 m).
gravity: 9.81            # [m/s^2]
robot: ../robots/romeo/robot.yaml  # relative to this file
gait:
  speed: 0.95            # [m/s]
  support_time: 0.166    # T_support [s]: 0.18 x 0.920
  flight_time: 0.110     # T_flight [s]: 0.12 x 0.920
  leg_length: 0.56       # l0 [m]
  step_eigenvalue: 0.0   # deadbeat foot placement; the gain is computed
  arm_swing_gain: -0.6   # k_arm (eq. 24), the paper's (-1.0: heading peak 6.1 deg, -0.8: 6.7 at width 0.12)
  # Step width and swing height set the legs' angular momentum about z, which the trunk
  # takes in flight: at the feet's 0.207 m spacing (swing 0.06 m) the trunk yawed
  # +-10-15 deg every step; 0.12 m: +-4.5 deg, 0.10 m: +-3.3, with 0.04 m swing +-2.9
  # (0.10 m leaves 17 mm between the 0.083 m wide soles).
  step_width: 0.10       # [m]
  swing_height: 0.04     # [m]
pattern:
  ramp_steps: 10         # the paper's 10
  hold_steps: 30
  # The start: at the 0.5 s default it rises to l0 + 58 mm, out of the leg's reach
  # (`runpattern robot check`); at 0.17 s (<= sqrt(20)/omega, no rise) the first
  # flight turned the trunk 4.9 deg, at 0.22 s 4.6, at 0.30 s 4.4 (a rise within reach).
  start_time: 0.30       # [s]
  sample_rate: 1000      # [Hz]
sim:
  controller: stabilised
  foot_contact:
    # Torsional friction of the flat sole [m]: mu * F_z * mean |r|, the mean distance of
    # its 0.179 x 0.083 m rectangle from the centre (0.052 m, mu = 1), as configs/g1_run.yaml.
    spinning_friction: 0.052
