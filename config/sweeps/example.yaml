# A small sweep (docs/sweeps.md): two routes, the configured robot, the
# default limits and the speed limits at a tenth, two seeds: 8 runs.
#   omni sweep config/sweeps/example.yaml
# Paths are relative to this file.
routes: [../waypoints/square.yaml, ../waypoints/diagonal.yaml]
controls:
  - {name: default}
  - {name: speed_tenth, set: {limits.max_vx_m_s: 0.08, limits.max_vy_m_s: 0.08, limits.max_wz_rad_s: 0.3}}
noise: [realistic]
seeds: {first: 1, count: 2}
