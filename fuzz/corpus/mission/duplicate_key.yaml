# expect: key=start line=4
cfplan: 1
start: {position: [0, 0, 0.5]}
start: {position: [0, 0, 0.6]}
waypoints:
  - {id: a, position: [1, 0, 1]}

