units: cm
waypoints:
  - {x: 100, y: 0}
  - {x: 300, y: 0}
