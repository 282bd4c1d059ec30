# expect: key=waypoints[0].position line=6
cfplan: 1
workspace: {min: [-2, -2, 0], max: [2, 2, 2.5]}
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: by-the-wall, position: [1.95, 0, 1]}
