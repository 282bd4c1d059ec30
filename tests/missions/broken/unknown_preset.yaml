# expect: key=vehicle line=3
cfplan: 1
vehicle: cf3
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}

