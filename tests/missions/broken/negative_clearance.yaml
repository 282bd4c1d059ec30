# expect: key=clearance line=3
cfplan: 1
clearance: -0.1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}

