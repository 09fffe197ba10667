# A diamond of diagonal legs, the heading turning 45 deg on each leg
# (diagonal motion and rotation at once).
name: diamond-rotate
units: cm
mode: trajectory
start: {x: 0, y: 0, heading: 0}
waypoints:
  - {x: 60, y: 60, heading: 45}
  - {x: 120, y: 0, heading: 90}
  - {x: 60, y: -60, heading: 45}
  - {x: 0, y: 0, heading: 0}
