# A short route for the sweep tests: 15 cm along y, then 10 cm back along x.
name: short-strafe
units: cm
mode: drive_forward
start: {x: 0, y: 0, heading: 0}
waypoints:
  - {x: 0, y: 15}
  - {x: -10, y: 15}
