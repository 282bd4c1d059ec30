# expect: key=start line=2
cfplan: 1
waypoints:
  - {id: a, position: [1, 0, 1]}

