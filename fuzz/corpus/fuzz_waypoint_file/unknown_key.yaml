units: cm
waypoints:
  - {x: 10, y: 0}
  - {x: 20, yy: 0}
