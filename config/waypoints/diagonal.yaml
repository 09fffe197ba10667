# Two diagonals and two strafes (a bow tie), heading held: every leg moves
# on both body axes at once, which is where per-axis limits bend a path.
name: bow-tie-diagonals
units: cm
mode: trajectory
start: {x: 0, y: 0, heading: 0}
waypoints:
  - {x: 100, y: 60}
  - {x: 100, y: 0}
  - {x: 0, y: 60}
  - {x: 0, y: 0}
