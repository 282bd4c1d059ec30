# expect: key=limits.velocity line=4
cfplan: 1
limits:
  velocity: 1e-300
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}
