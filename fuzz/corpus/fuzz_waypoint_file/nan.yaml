waypoints:
  - {x: .nan, y: 0}
