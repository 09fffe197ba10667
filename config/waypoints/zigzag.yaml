# Many turns: a zigzag out and a straight line back, heading held
# (seven corners, 2.9 m).
name: zigzag
units: cm
mode: trajectory
start: {x: 0, y: 0, heading: 0}
waypoints:
  - {x: 20, y: 30}
  - {x: 40, y: 0}
  - {x: 60, y: 30}
  - {x: 80, y: 0}
  - {x: 100, y: 30}
  - {x: 120, y: 0}
  - {x: 0, y: 0}
