# expect: key=waypoints[0].position line=6
cfplan: 1
workspace: {min: [-1, -1, 0], max: [1, 1, 2]}
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1.5, 0, 1]}

