waypoints:
  - {x: 10}
