# Noise profile "realistic" (the default): an MPU-9250-class IMU, 500-line x4
# quadrature encoders and follower wheels whose diameter is known to a fraction
# of a percent. The CLI accuracy targets are measured on this profile.
# Sources:
#  [PS]  InvenSense MPU-9250 Product Specification, PS-MPU-9250A-01 rev. 1.1
#        (2016), Tables 1-3 (gyro, accel) and the AK8963 magnetometer section.
#  [ASM] stated assumption: the datasheet gives no figure; the value is a
#        typical magnitude for this class of device or installation, chosen to
#        be no kinder than the datasheet-level terms.
# White noise: a density N [unit/sqrt(Hz)] sampled at the IMU rate f
# (robot.yaml imu.rate_hz) gives a per-sample sigma = N * sqrt(f).

gyro:
  # [PS] rate noise spectral density 0.01 deg/s/sqrt(Hz) = 1.745e-4 rad/s/sqrt(Hz)
  # (at 100 Hz: 0.1 deg/s rms, the datasheet's "total RMS noise").
  noise_density_rad_s_sqrt_hz: 1.745e-4
  # [PS] initial zero-rate-output tolerance +-5 deg/s = 0.0873 rad/s;
  # drawn uniform in +-max per axis at start-up (hosts calibrate at rest).
  bias_initial_max_rad_s: 0.0873
  # [ASM] bias random walk 5e-5 rad/s/sqrt(s) (0.17 deg/s after 1 h); the
  # datasheet specifies ZRO variation over temperature only (+-30 deg/s, -40..85 C).
  bias_random_walk_rad_s_sqrt_s: 5.0e-5
  # [PS] Table 1, sensitivity scale factor tolerance +-3 % at 25 C: the
  # diagonal of the gyro matrix M is 1 + e, e uniform in +-max per axis.
  scale_error_max_rel: 0.03
  # [PS] Table 1, cross-axis sensitivity +-2 %: each off-diagonal of M uniform
  # in +-max (package alignment and axis orthogonality together).
  cross_axis_max_rel: 0.02
  # [PS] Table 1, nonlinearity +-0.1 % (best-fit straight line), as a fraction
  # of the configured full scale (+-250 deg/s, the firmware's FS_SEL = 0).
  nonlinearity_max_rel_fs: 0.001
accel:
  # [PS] noise power spectral density 300 ug/sqrt(Hz) = 2.942e-3 m/s^2/sqrt(Hz)
  noise_density_m_s2_sqrt_hz: 2.942e-3
  # [PS] initial zero-g tolerance +-60 mg (x, y), +-80 mg (z) [m/s^2], uniform per axis
  bias_initial_max_m_s2: [0.588, 0.588, 0.785]
  # [PS] Table 2, initial calibration tolerance +-3 % (sensitivity scale):
  # diagonal of the accel matrix 1 + e, e uniform in +-max per axis.
  scale_error_max_rel: 0.03
  # [PS] Table 2, cross-axis sensitivity +-2 %: each off-diagonal uniform in +-max.
  cross_axis_max_rel: 0.02
mag:
  # [PS] AK8963 resolution 0.15 uT/LSB (16-bit output). [ASM] white noise of
  # 4 LSB = 0.6 uT rms per axis (no noise figure in [PS]).
  noise_t: 6.0e-7
  # [ASM] hard-iron offset of motors and battery near the sensor [T]
  # (~10 uT, a quarter of the Earth field; recovered by a calibration spin).
  hard_iron_t: [8.0e-6, -5.0e-6, 3.0e-6]
  # [ASM] soft-iron matrix, row-major, applied before the offset: +-4 % scale, 2 % cross-coupling
  soft_iron: [1.04, 0.02, 0.0,
              0.02, 0.97, 0.0,
              0.0,  0.0,  1.0]
follower:
  # [ASM] true diameter = nominal * (1 + e), e ~ N(0, 0.002): a 58 mm wheel
  # measured to ~0.1 mm (a fraction of a percent), drawn per follower at start-up.
  diameter_error_rel: 0.002
  # [ASM] spring-loaded follower wheels under-read by 0.1 % on average (slip).
  slip_mean_rel: 0.001
  # [ASM] random slip: sigma = 1 mm per sqrt(m) travelled (white, per physics step).
  slip_noise_m_sqrt_m: 0.001
  # [ASM] mount errors, drawn per follower at start-up: the contact point is
  # off its drawing by up to +-1 mm per axis (a machined bracket with a
  # spring-loaded arm, positioned to a drilling tolerance; the tyre's contact
  # patch itself is ~1 mm wide), and the rolling direction by up to +-0.3 deg
  # (5.2 mrad: 0.1 mm over the 20 mm axle bore of a careful build).
  position_error_max_m: 0.001
  direction_error_max_rad: 0.00524
