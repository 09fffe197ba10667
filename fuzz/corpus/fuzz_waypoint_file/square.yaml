# The paper's square trajectory (Sec. IV.B.3.a, Fig. 8):
# X = {0, 120, 120, 0, 0}, Y = {0, 0, -120, -120, 0} cm, heading held.
# The paper's robot: max abs error 10.4 cm in x, 12.24 cm in y; stopped at (-11.27, -10.3) cm.
name: paper-square
units: cm
mode: trajectory
start: {x: 0, y: 0, heading: 0}
waypoints:
  - {x: 120, y: 0}
  - {x: 120, y: -120}
  - {x: 0, y: -120}
  - {x: 0, y: 0}
