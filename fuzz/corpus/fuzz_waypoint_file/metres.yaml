name: metres
units: m
mode: trajectory
start: {x: 0.1, y: -0.2, heading: 90}
tolerance: {position: 0.004, heading: 0.4}
max_speed: 0.25
waypoints:
  - {x: 0.5, y: -0.2, heading: 180}
  - {x: 0.5, y: 0.3}
