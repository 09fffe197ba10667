# A short route for the sweep tests: 20 cm along x.
name: short-forward
units: cm
mode: drive_forward
start: {x: 0, y: 0, heading: 0}
waypoints:
  - {x: 20, y: 0}
