# Walking of a third-party humanoid: Unitree G1 (robots/g1/robot.yaml) at 0.45 m/s,
# ZMP preview control on the cart-table model, as configs/talos_walk.yaml, with the
# robot's own gains (derived from its joint inertias and actuators.yaml's rotors) and
# its own sole. The step period is the 0.6 s of the other walks scaled to G1's leg as
# its run's timing (docs/robots.md): 0.6 x sqrt(0.637/0.72) = 0.564 s, a 0.254 m step.
# com_height: its nominal stance's CoM height at l0 = 0.56 m (robots/g1/robot.yaml).
# It walks with the CoP margin below (docs/robots.md, Walking, "Sixth pass").
gravity: 9.81              # [m/s^2]
robot: ../robots/g1/robot.yaml  # relative to this file
gait:
  kind: walk
  speed: 0.45              # [m/s]
  step_period: 0.564       # one step, double + single support [s]
  double_support_ratio: 0.2
  step_width: 0.237        # the feet's spacing (stance.foot_spacing_m) [m]
  swing_height: 0.05       # [m]
  steps: 24                # first and last are half steps
  com_height: 0.6424       # whole-body CoM height [m]
  arm_swing_gain: -0.4     # k_arm (eq. 24): at -0.6 / -0.5 the left wrist is 0.1 mm out of reach (t = 2.618 / 2.674 s)
preview:
  window: 1.6              # [s]
  weight_zmp_error: 1.0    # Qe
  weight_jerk: 1.0e-6      # R
pattern:
  start_time: 2.0          # standing before and after [s]
  sample_rate: 1000        # [Hz]
sim:
  controller: stabilised
  # No walk_ankle_kv and no walk_attitude_kp: both derived by the stabiliser from
  # the body over a loaded ankle (docs/robots.md, Walking). The attitude damping acts
  # between the light pelvis and the thigh, bounded like the hips' own kv (as JVRC-1).
  walk_attitude_kv: 50.0   # [N·m·s/rad]
  # CoP margin 8 mm instead of the default 20 mm: G1's sole is 66 mm wide, and 20 mm
  # left the stance ankle roll 13 mm of CoP either side (4.3 N·m at its 330 N); the
  # stance ankle roll yielded and the body rolled out over the stance foot. Measured
  # (runpattern simulate configs/g1_walk.yaml --set sim.walk_cop_margin=M): M = 0 /
  # 0.006 / 0.008 / 0.010 / 0.013 m walk (0.41-0.43 m/s, no fall), 0.015 / 0.017 /
  # 0.020 fall at 5.25 / 5.11 / 4.24 s; 0.008 sits inside the window.
  walk_cop_margin: 0.008   # [m]
