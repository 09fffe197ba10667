# Noise profile "paper-like": sloppier sensors, sized to reproduce the order of
# the paper's errors (centimetres over a 120 cm square, degrees of heading).
# Keys and units as in realistic.yaml; every term is about 3-10 x worse.
gyro:
  noise_density_rad_s_sqrt_hz: 8.7e-4     # 0.05 deg/s/sqrt(Hz), 5 x realistic
  bias_initial_max_rad_s: 0.0873          # +-5 deg/s, as realistic
  bias_random_walk_rad_s_sqrt_s: 5.0e-4   # 10 x realistic
  scale_error_max_rel: 0.03               # datasheet terms as realistic ([PS] Table 1)
  cross_axis_max_rel: 0.02
  nonlinearity_max_rel_fs: 0.001
accel:
  noise_density_m_s2_sqrt_hz: 1.0e-2      # ~1 mg/sqrt(Hz)
  bias_initial_max_m_s2: [0.588, 0.588, 0.785]
  scale_error_max_rel: 0.03                # as realistic ([PS] Table 2)
  cross_axis_max_rel: 0.02
mag:
  noise_t: 2.0e-6                          # 2 uT rms
  hard_iron_t: [2.0e-5, -1.5e-5, 8.0e-6]   # about half the Earth field
  soft_iron: [1.10, 0.05, 0.0,
              0.05, 0.92, 0.0,
              0.0,  0.0,  1.0]
follower:
  diameter_error_rel: 0.01                 # 1 % diameter uncertainty
  slip_mean_rel: 0.02                      # 2 % under-reading (paper blames follower slip)
  slip_noise_m_sqrt_m: 0.005               # 5 mm per sqrt(m)
  position_error_max_m: 0.003              # +-3 mm: a hand-built mount
  direction_error_max_rad: 0.01745         # +-1 deg
