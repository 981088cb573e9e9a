# A run of a third-party humanoid: Unitree G1 from the example-robot-data package
# (robots/g1/robot.yaml), the paper's Table 1 timing scaled to its leg. Its leg reaches
# l_leg = 0.637 m (hip-pitch to ankle-pitch axis, `runpattern robot check`):
# times x sqrt(0.637/0.72) = 0.940, speed for Froude v^2/(g l_leg) = 0.15:
# sqrt(0.15 * 9.81 * 0.637) = 0.97 m/s.
gravity: 9.81            # [m/s^2]
robot: ../robots/g1/robot.yaml  # relative to this file
gait:
  speed: 0.97            # [m/s]
  support_time: 0.169    # T_support [s]: 0.18 x 0.940
  flight_time: 0.113     # T_flight [s]: 0.12 x 0.940
  leg_length: 0.56       # l0 [m]: the IK's window (robots/g1/robot.yaml)
  step_eigenvalue: 0.0   # deadbeat foot placement; the gain is computed
  arm_swing_gain: -0.6   # k_arm (eq. 24), the paper's
  step_width: 0.12       # [m]: the feet's 0.237 m spacing also runs, but turns more (peak heading 17.7 deg, 0.89 m/s)
  swing_height: 0.075    # [m]: 0.08 x 0.940
pattern:
  ramp_steps: 6
  hold_steps: 30
  start_time: 0.5        # [s]
  sample_rate: 1000      # [Hz]
sim:
  controller: stabilised
  foot_contact:
    # Torsional friction of the flat sole [m]: a sole pressed evenly twists against
    # mu * F_z * mean |r|, the mean distance of its 0.176 x 0.066 m rectangle from the
    # centre (0.049 m, mu = 1). pybullet's default 0 lets the stance foot spin freely;
    # with it the start's heading peak (10.4 deg at t = 0.74 s) is gone (docs/robots.md).
    spinning_friction: 0.049
