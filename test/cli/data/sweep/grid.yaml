# The sweep tests' grid: 2 routes x 1 robot x 2 controls x 1 noise x 3 seeds.
routes: [short_forward.yaml, short_strafe.yaml]
robots:
  - {name: r0, plant: ../../../../config/robot.yaml}
controls:
  - {name: default}
  - {name: slow, set: {route.max_speed_m_s: 0.15, limits.max_vx_m_s: 0.4}}
noise: [realistic]
seeds: {first: 1, count: 3}
