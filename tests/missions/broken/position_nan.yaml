# expect: key=waypoints[0].position[1] line=5
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, .nan, 1]}

