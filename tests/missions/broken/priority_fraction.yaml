# expect: key=waypoints[0].priority line=5
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1], priority: 1.5}

