# expect: key=limits.yaw_rate line=4
cfplan: 1
limits:
  yaw_rate: 1.0e-9
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}
