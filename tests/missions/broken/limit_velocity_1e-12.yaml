# expect: key=limits.velocity line=4
cfplan: 1
limits:
  velocity: 1.0e-12
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}
