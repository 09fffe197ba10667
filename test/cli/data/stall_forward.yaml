# test_stall.cpp: 0.4 m straight ahead. On a floor without friction the
# wheels spin and the body stays where it is: a stall, then the route's time
# budget ends the run. (The arena check keeps every route clear of the
# walls, so a wall cannot be driven into from a waypoint file.)
name: stall-forward
units: m
mode: trajectory
start: {x: 0, y: 0, heading: 0}
waypoints:
  - {x: 0.4, y: 0}
