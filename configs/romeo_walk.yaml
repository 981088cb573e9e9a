# Walking of a third-party humanoid nobody tuned for: Romeo (robots/romeo/robot.yaml)
# at 0.45 m/s, ZMP preview control on the cart-table model, as configs/g1_walk.yaml,
# with the robot's own derived gains and its own sole, and the stabiliser's defaults.
# Its ankle pitch turns only 30 deg and its leg reaches 0.610 m: the CoM height and
# the step length leave a narrow window (measured, `runpattern simulate ... --set`):
# - step_period: the other walks' 0.6 s scaled to its leg, 0.6 x sqrt(0.610/0.72) =
#   0.552 s (0.248 m steps), put a stance LAnklePitch 0.1 mrad past its stop at
#   2.554 s (com_height 0.6457), or a leg 29-45 um out of reach (0.652 / 0.66 m);
#   0.45 s: the ankle past at 2.471 s. At 0.4 s (0.18 m steps), as iCub's, it walks.
# - com_height: the nominal stance's 0.6457 m at l0 = 0.56 m (robot.yaml) plus 9 mm:
#   at 0.4 s steps 0.6457 / 0.650 m put the stance ankle 0.1-0.5 mrad past its stop
#   (t = 2.43 / 2.48 s), 0.661 m a leg 61 um out of reach at 11.17 s; 0.653 and
#   0.658 m walk (25 steps, 0.433 / 0.435 m/s).
# It walks 24 steps at 0.437 m/s with the heading swinging -7.7 .. +1.5 deg. It is
# fragile (docs/robots.md, Romeo): arm_swing_gain -0.3 fell at 6.47 s, the sole's
# torsional friction (sim.foot_contact.spinning_friction 0.052, the run's) at 7.05 s.
gravity: 9.81              # [m/s^2]
robot: ../robots/romeo/robot.yaml  # relative to this file
gait:
  kind: walk
  speed: 0.45              # [m/s]
  step_period: 0.4         # one step, double + single support [s]
  double_support_ratio: 0.2
  step_width: 0.207        # the feet's spacing (stance.foot_spacing_m) [m]
  swing_height: 0.05       # [m]
  steps: 24                # first and last are half steps
  com_height: 0.655        # whole-body CoM height [m]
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
