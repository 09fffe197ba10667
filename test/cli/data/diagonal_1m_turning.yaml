# The diagonal of diagonal_1m.yaml turning to face +y (90 deg) on the way:
# the yaw-rate limit tests (test_limited_runs.cpp).
name: diagonal-1m-turning
units: cm
mode: trajectory
start: {x: 0, y: 0, heading: 0}
waypoints:
  - {x: 100, y: 100, heading: 90}
