# expect: key=waypoints[0].position[2] line=5
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, high]}

