# Strafing with rotation: the paper's 1.2 m square, turning 90 deg on every
# leg while it translates, so each leg sweeps the motion through every body
# direction.
name: strafe-rotate-square
units: cm
mode: trajectory
start: {x: 0, y: 0, heading: 0}
waypoints:
  - {x: 120, y: 0, heading: 90}
  - {x: 120, y: -120, heading: 180}
  - {x: 0, y: -120, heading: -90}
  - {x: 0, y: 0, heading: 0}
