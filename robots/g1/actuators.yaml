# Unitree G1 (29 DoF, rev 1.0) drives: what the URDF does not carry. Reflected rotor
# inertia at each joint from Unitree's motor data as published in mjlab
# (github.com/mujocolab/mjlab, src/mjlab/asset_zoo/robots/unitree_g1/g1_constants.py):
# a two-stage planetary gearbox with rotor, carrier and output inertias (J_m, J_c, J_o)
# [kg·m²] and stage ratios (N1, N2) reflects J = J_m·(N1·N2)² + J_c·N2² + J_o. Here
# gear_ratio = N1·N2 and rotor_inertia_kgm2 = J / (N1·N2)² (the equivalent rotor, so
# that gear_ratio² × rotor_inertia_kgm2 = J):
#   5020: J_m, J_c, J_o = 1.390e-05, 1.700e-06, 1.690e-05; N1, N2 = 3.5556, 4.5000; J = 0.00360972; 37 rad/s, 25 N·m
#   7520-14: J_m, J_c, J_o = 4.890e-05, 9.800e-06, 5.330e-05; N1, N2 = 4.5000, 3.1818; J = 0.0101775; 32 rad/s, 88 N·m
#   7520-22: J_m, J_c, J_o = 4.890e-05, 1.090e-05, 7.380e-05; N1, N2 = 4.5000, 5.0000; J = 0.0251019; 20 rad/s, 139 N·m
#   4010: J_m, J_c, J_o = 6.800e-06, 0.000e+00, 0.000e+00; N1, N2 = 5.0000, 5.0000; J = 0.00425; 22 rad/s, 5 N·m
# The ankles and the waist's roll and pitch are 4-bar linkages driven by two 5020s;
# as mjlab does, taken at a nominal 1:1 linkage: twice one motor's inertia. Velocity
# and torque limits are the URDF's <limit> (the motors' own for single drives; the
# linkage joints' 30 rad/s and 35 N·m for the ankles and the waist's roll and pitch).
left_hip_pitch_joint:  # 7520-14
  gear_ratio: 14.3182
  rotor_inertia_kgm2: 4.96439e-05
  velocity_limit_rad_s: 32
  torque_limit_Nm: 88
left_hip_roll_joint:  # 7520-22
  gear_ratio: 22.5
  rotor_inertia_kgm2: 4.9584e-05
  velocity_limit_rad_s: 20
  torque_limit_Nm: 139
left_hip_yaw_joint:  # 7520-14
  gear_ratio: 14.3182
  rotor_inertia_kgm2: 4.96439e-05
  velocity_limit_rad_s: 32
  torque_limit_Nm: 88
left_knee_joint:  # 7520-22
  gear_ratio: 22.5
  rotor_inertia_kgm2: 4.9584e-05
  velocity_limit_rad_s: 20
  torque_limit_Nm: 139
left_ankle_pitch_joint:  # 5020 x2
  gear_ratio: 16
  rotor_inertia_kgm2: 2.8201e-05
  velocity_limit_rad_s: 30
  torque_limit_Nm: 35
left_ankle_roll_joint:  # 5020 x2
  gear_ratio: 16
  rotor_inertia_kgm2: 2.8201e-05
  velocity_limit_rad_s: 30
  torque_limit_Nm: 35
right_hip_pitch_joint:  # 7520-14
  gear_ratio: 14.3182
  rotor_inertia_kgm2: 4.96439e-05
  velocity_limit_rad_s: 32
  torque_limit_Nm: 88
right_hip_roll_joint:  # 7520-22
  gear_ratio: 22.5
  rotor_inertia_kgm2: 4.9584e-05
  velocity_limit_rad_s: 20
  torque_limit_Nm: 139
right_hip_yaw_joint:  # 7520-14
  gear_ratio: 14.3182
  rotor_inertia_kgm2: 4.96439e-05
  velocity_limit_rad_s: 32
  torque_limit_Nm: 88
right_knee_joint:  # 7520-22
  gear_ratio: 22.5
  rotor_inertia_kgm2: 4.9584e-05
  velocity_limit_rad_s: 20
  torque_limit_Nm: 139
right_ankle_pitch_joint:  # 5020 x2
  gear_ratio: 16
  rotor_inertia_kgm2: 2.8201e-05
  velocity_limit_rad_s: 30
  torque_limit_Nm: 35
right_ankle_roll_joint:  # 5020 x2
  gear_ratio: 16
  rotor_inertia_kgm2: 2.8201e-05
  velocity_limit_rad_s: 30
  torque_limit_Nm: 35
waist_yaw_joint:  # 7520-14
  gear_ratio: 14.3182
  rotor_inertia_kgm2: 4.96439e-05
  velocity_limit_rad_s: 32
  torque_limit_Nm: 88
waist_roll_joint:  # 5020 x2
  gear_ratio: 16
  rotor_inertia_kgm2: 2.8201e-05
  velocity_limit_rad_s: 30
  torque_limit_Nm: 35
waist_pitch_joint:  # 5020 x2
  gear_ratio: 16
  rotor_inertia_kgm2: 2.8201e-05
  velocity_limit_rad_s: 30
  torque_limit_Nm: 35
left_shoulder_pitch_joint:  # 5020
  gear_ratio: 16
  rotor_inertia_kgm2: 1.41005e-05
  velocity_limit_rad_s: 37
  torque_limit_Nm: 25
left_shoulder_roll_joint:  # 5020
  gear_ratio: 16
  rotor_inertia_kgm2: 1.41005e-05
  velocity_limit_rad_s: 37
  torque_limit_Nm: 25
left_shoulder_yaw_joint:  # 5020
  gear_ratio: 16
  rotor_inertia_kgm2: 1.41005e-05
  velocity_limit_rad_s: 37
  torque_limit_Nm: 25
left_elbow_joint:  # 5020
  gear_ratio: 16
  rotor_inertia_kgm2: 1.41005e-05
  velocity_limit_rad_s: 37
  torque_limit_Nm: 25
left_wrist_roll_joint:  # 5020
  gear_ratio: 16
  rotor_inertia_kgm2: 1.41005e-05
  velocity_limit_rad_s: 37
  torque_limit_Nm: 25
left_wrist_pitch_joint:  # 4010
  gear_ratio: 25
  rotor_inertia_kgm2: 6.8e-06
  velocity_limit_rad_s: 22
  torque_limit_Nm: 5
left_wrist_yaw_joint:  # 4010
  gear_ratio: 25
  rotor_inertia_kgm2: 6.8e-06
  velocity_limit_rad_s: 22
  torque_limit_Nm: 5
right_shoulder_pitch_joint:  # 5020
  gear_ratio: 16
  rotor_inertia_kgm2: 1.41005e-05
  velocity_limit_rad_s: 37
  torque_limit_Nm: 25
right_shoulder_roll_joint:  # 5020
  gear_ratio: 16
  rotor_inertia_kgm2: 1.41005e-05
  velocity_limit_rad_s: 37
  torque_limit_Nm: 25
right_shoulder_yaw_joint:  # 5020
  gear_ratio: 16
  rotor_inertia_kgm2: 1.41005e-05
  velocity_limit_rad_s: 37
  torque_limit_Nm: 25
right_elbow_joint:  # 5020
  gear_ratio: 16
  rotor_inertia_kgm2: 1.41005e-05
  velocity_limit_rad_s: 37
  torque_limit_Nm: 25
right_wrist_roll_joint:  # 5020
  gear_ratio: 16
  rotor_inertia_kgm2: 1.41005e-05
  velocity_limit_rad_s: 37
  torque_limit_Nm: 25
right_wrist_pitch_joint:  # 4010
  gear_ratio: 25
  rotor_inertia_kgm2: 6.8e-06
  velocity_limit_rad_s: 22
  torque_limit_Nm: 5
right_wrist_yaw_joint:  # 4010
  gear_ratio: 25
  rotor_inertia_kgm2: 6.8e-06
  velocity_limit_rad_s: 22
  torque_limit_Nm: 5
