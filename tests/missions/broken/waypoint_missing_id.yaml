# expect: key=waypoints[1].id line=6
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}
  - position: [1, 1, 1]
    priority: 1

