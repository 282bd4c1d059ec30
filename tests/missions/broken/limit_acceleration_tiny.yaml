# expect: key=limits.acceleration line=4
cfplan: 1
limits:
  acceleration: 1.0e-5
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}
