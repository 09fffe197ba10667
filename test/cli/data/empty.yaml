name: empty
waypoints: []
