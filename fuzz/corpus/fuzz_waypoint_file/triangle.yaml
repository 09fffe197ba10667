# The paper's triangle trajectory (Sec. IV.B.3.b, Fig. 9):
# X = {0, 120, 60, 0}, Y = {0, 0, 60, 0} cm, heading held.
# The paper's robot: max abs error 22.1 cm in x, 12.3 cm in y.
name: paper-triangle
units: cm
mode: trajectory
start: {x: 0, y: 0, heading: 0}
waypoints:
  - {x: 120, y: 0}
  - {x: 60, y: 60}
  - {x: 0, y: 0}
