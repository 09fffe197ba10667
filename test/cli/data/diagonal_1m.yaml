# A diagonal route for the limit tests (test_limited_runs.cpp): from the
# origin to (1 m, 1 m), heading held at 0, so the body-frame velocity has
# equal vx and vy and a lowered limit on one axis must not bend the line.
name: diagonal-1m
units: cm
mode: trajectory
start: {x: 0, y: 0, heading: 0}
waypoints:
  - {x: 100, y: 100}
