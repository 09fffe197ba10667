# omni_robot calibration file: the systematic errors of one robot's follower
# encoders and IMU, each value with its 1-sigma uncertainty, the unit in the
# key name (docs/calibration.md). Written by `omni calibrate`; read by
# `omni run --calibration`, omni_driver's ~calibration_file and
# `omni mcu-emulator --calibration`, which refuse it for a robot.yaml whose
# follower geometry differs from nominal_followers below.
#   created:      2026-12-18T18:57:23Z
#   robot file:   config/robot.yaml
#   backend:      sim
#   measurements: simulator ground truth
#   UMBmark E_max,syst: 0.07930638526126116 m before, 0.005244820264774524 m after
format: omni_robot calibration 2
created_utc: "2026-12-18T18:57:23Z"
robot_file: "config/robot.yaml"
backend: "sim"
measurements: "simulator ground truth"

# robot.yaml's follower geometry the fit started from (base_link, REP-103)
nominal_followers:
  - position_m: [0, -0.2]
    rolling_direction: [1, 0]
    wheel_diameter_m: 0.058
    counts_per_rev: 2000
  - position_m: [0.2, 0]
    rolling_direction: [0, 1]
    wheel_diameter_m: 0.058
    counts_per_rev: 2000
  - position_m: [-0.2, 0]
    rolling_direction: [0, -1]
    wheel_diameter_m: 0.058
    counts_per_rev: 2000

# What the data observe of each follower: effective diameter [m] (metres per
# count = pi D / counts_per_rev), rolling direction atan2(u_y, u_x) [rad], lever
# arm (p x u)_z [m]. The contact's position along u is robot.yaml's.
followers:
  - diameter_m: {value: 0.058201905709730904, sigma: 4.5608258652131066e-05}
    direction_rad: {value: -0.005057454105577092, sigma: 0.0003612252543347065}
    lever_arm_m: {value: 0.20048503408006782, sigma: 0.00027097246229993067}
  - diameter_m: {value: 0.05815789451413783, sigma: 4.6090751360675806e-05}
    direction_rad: {value: 1.5696919548187631, sigma: 0.0003519925863246339}
    lever_arm_m: {value: 0.19985898709220318, sigma: 0.0002716882623201558}
  - diameter_m: {value: 0.05794644852240683, sigma: 4.5938178363264296e-05}
    direction_rad: {value: -1.571358357515341, sigma: 0.00035250882610786204}
    lever_arm_m: {value: 0.2008542730196666, sigma: 0.0002720491370848822}

# z-gyro scale factor, measured rate / true rate [-]
gyro_z_scale: {value: 1.0178375074032908, sigma: 9.360181013920447e-05}

# accelerometer reading at rest on a level floor (ZYX Euler, FLU) [rad]
accel_level:
  roll_rad: {value: -0.04415166120149373, sigma: 0.00021581492384477964}
  pitch_rad: {value: -0.05194980300985037, sigma: 0.00022260882291043162}

# horizontal hard iron b [T] and soft iron S (row-major 2x2, [-]): m = S (raw - b);
# used only if calibrated (the vertical terms need a tilted robot)
magnetometer:
  calibrated: true
  hard_iron_x_t: {value: 8.004410598402346e-06, sigma: 1.6801716657303737e-08}
  hard_iron_y_t: {value: -5.011304876252648e-06, sigma: 1.9774570570077756e-08}
  soft_iron: [0.9660309183402945, -0.019758154255780726, -0.019758154255780726, 1.0355676673147611]
  soft_iron_sigma: [0.00042246162175741157, 0.0005200223271476403, 0.0005200223271476403, 0.00045221553459736443]

# RMS residuals of the fit at the measurement points
fit:
  residual_position_rms_m: 0.0018231571394151799
  residual_heading_rms_rad: 0.0021317940530324866

# robot time of the routine and of the UMBmark validation; E_max,syst (Borenstein:
# the larger of the CW and CCW centroid distances) with robot.yaml's and these values
validation:
  routine_duration_s: 128.83
  validation_duration_s: 56.07000000000002
  umbmark_before_m: 0.07930638526126116
  umbmark_after_m: 0.005244820264774524
