# expect: key=finish line=4
cfplan: 1
start: {position: [0, 0, 0.5]}
finish: home
waypoints:
  - {id: a, position: [1, 0, 1]}

