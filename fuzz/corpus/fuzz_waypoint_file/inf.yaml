waypoints:
  - {x: 0, y: .inf}
