# The paper's Figure 8 setting: the Table 1 pattern at zero speed (hopping in
# place) on HRP1 in the faithful mode, joint PD on the IK references (eq. 23).
# make figure8 runs it with and without the landing modification (Fig. 9):
#   runpattern simulate configs/hrp1_hop.yaml --set sim.landing_modification=false ...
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
  duration: 2.0          # [s]: both variants fall later (2.3 s with, 3.8 s without)
  snapshots: 4
  gif_frames: 0
