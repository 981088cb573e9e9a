# Walking baseline at 0.5 m/s (the paper's Table 3) for the HRP1-class robot:
# ZMP preview control on the cart-table model (Kajita et al. 2003).
gravity: 9.81              # [m/s^2]
robot: ../robots/hrp1/robot.yaml  # relative to this file
gait:
  kind: walk
  speed: 0.5               # [m/s]
  step_period: 0.6         # one step, double + single support [s]; step length 0.3 m
  double_support_ratio: 0.2
  step_width: 0.2          # lateral distance between the feet [m]
  swing_height: 0.05       # [m]
  steps: 24                # first and last are half steps
  com_height: 0.7932       # whole-body CoM height [m]: HRP1 nominal stance at l0 (robots/hrp1/README.md)
  arm_swing_gain: -0.6     # k_arm (eq. 24), as when running
preview:
  window: 1.6              # [s]
  weight_zmp_error: 1.0    # Qe
  weight_jerk: 1.0e-6      # R
pattern:
  start_time: 2.0          # standing before and after [s]
  sample_rate: 1000        # [Hz]
sim:
  # stabilised: eq. 23 plus the walking stabiliser (runpattern/sim/controllers/
  # walking/): stance-ankle damping, CoP kept walk_cop_margin inside the
  # sole, trunk attitude feedback on the stance hips. paper_pd (eq. 23 alone) also
  # walks with the gains below, but its measured ZMP rides the toe/heel edge in a
  # third of the single-support samples.
  controller: stabilised
  dt: 0.001                # [s]
  friction: 1.0
  solver_iterations: 50
  rotor_inertia: true
  # Walking needs stiff joints: with the built-in running gains (kp 1e4, ankles 2e3)
  # the stance ankle yields 0.03-0.07 rad under the 1150 N single-support load, the
  # measured ZMP runs onto the sole's edge, the foot rolls and spins (yaw) and the
  # robot falls at 4.2 s. kv is bounded by the joint's own inertia (rotor included):
  # explicit damping needs kv·dt/I < 2, i.e. ankles below about 250 N·m·s/rad.
  gains:
    hip_yaw: {kp: 50000.0, kv: 100.0}
    hip_roll: {kp: 200000.0, kv: 500.0}
    hip_pitch: {kp: 200000.0, kv: 500.0}
    knee: {kp: 200000.0, kv: 500.0}
    ankle: {kp: 100000.0, kv: 200.0}
  walk_cop_margin: 0.02    # [m]
  walk_attitude_kp: 5000.0 # [N·m/rad]
  walk_attitude_kv: 500.0  # [N·m·s/rad]
  walk_ankle_kv: 1000.0    # [N·m·s/rad], at full load
