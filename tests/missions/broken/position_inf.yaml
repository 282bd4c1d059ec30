# expect: key=start.position[0] line=3
cfplan: 1
start: {position: [-.inf, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}

