# expect: key=waypoints[0].position line=5
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0]}

