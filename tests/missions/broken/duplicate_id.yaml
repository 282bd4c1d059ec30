# expect: key=waypoints[1].id line=6
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}
  - {id: a, position: [2, 0, 1]}

