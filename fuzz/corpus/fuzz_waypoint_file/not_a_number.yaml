waypoints:
  - {x: ten, y: 0}
