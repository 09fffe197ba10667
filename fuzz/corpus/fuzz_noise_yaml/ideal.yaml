# Noise profile "ideal": no injected noise, bias, disturbance or slip.
# What remains is physical and deterministic: encoder quantization (counts per
# revolution in robot.yaml) and the Bullet contact dynamics.
# Keys and units as in realistic.yaml.
gyro:
  noise_density_rad_s_sqrt_hz: 0.0
  bias_initial_max_rad_s: 0.0
  bias_random_walk_rad_s_sqrt_s: 0.0
  scale_error_max_rel: 0.0
  cross_axis_max_rel: 0.0
  nonlinearity_max_rel_fs: 0.0
accel:
  noise_density_m_s2_sqrt_hz: 0.0
  bias_initial_max_m_s2: [0.0, 0.0, 0.0]
  scale_error_max_rel: 0.0
  cross_axis_max_rel: 0.0
mag:
  noise_t: 0.0
  hard_iron_t: [0.0, 0.0, 0.0]
  soft_iron: [1.0, 0.0, 0.0,
              0.0, 1.0, 0.0,
              0.0, 0.0, 1.0]
follower:
  diameter_error_rel: 0.0
  slip_mean_rel: 0.0
  slip_noise_m_sqrt_m: 0.0
  position_error_max_m: 0.0
  direction_error_max_rad: 0.0
