# The paper's centred-turning test (Sec. IV.B.1, Fig. 6): turn to face
# (100, 100) cm (45 deg), then drive forward to it.
# The paper's robot: 4 deg heading error, 1 cm (text) / 4.2 cm (conclusion) position error.
name: paper-centered-turn
units: cm
mode: centered_turn
start: {x: 0, y: 0, heading: 0}
waypoints:
  - {x: 100, y: 100}
