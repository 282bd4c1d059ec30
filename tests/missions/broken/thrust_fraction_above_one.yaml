# expect: key=limits.motor_thrust_fraction line=3
cfplan: 1
limits: {motor_thrust_fraction: 1.2}
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}

