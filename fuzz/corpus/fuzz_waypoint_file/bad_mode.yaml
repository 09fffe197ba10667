mode: zigzag
waypoints:
  - {x: 1, y: 0}
