name: bad
waypoints:
  - {x: 1, y: [2
