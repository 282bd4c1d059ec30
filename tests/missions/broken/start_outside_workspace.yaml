# expect: key=start.position line=4
cfplan: 1
workspace: {min: [-1, -1, 0], max: [1, 1, 2]}
start: {position: [0, 0, 2.5]}
waypoints:
  - {id: a, position: [0.5, 0, 1]}

