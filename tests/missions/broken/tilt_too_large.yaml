# expect: key=limits.tilt line=3
cfplan: 1
limits: {tilt: 2.0}
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}

