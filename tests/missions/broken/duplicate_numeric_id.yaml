# expect: key=waypoints[1].id line=6
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: 7, position: [1, 0, 1]}
  - {id: "7", position: [2, 0, 1]}

