units: inches
waypoints:
  - {x: 1, y: 0}
