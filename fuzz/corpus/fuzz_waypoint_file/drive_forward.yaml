# The paper's driving-forward test (Sec. IV.B.2, Fig. 7): along world x to
# x = 125 cm, then along world y to y = 100 cm, heading held.
# The paper's robot: 5 cm error in x, 2 cm in y.
name: paper-drive-forward
units: cm
mode: drive_forward
start: {x: 0, y: 0, heading: 0}
waypoints:
  - {x: 125, y: 100}
