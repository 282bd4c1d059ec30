# expect: key=limits.jerk line=3
cfplan: 1
limits: {velocity: 1, jerk: 5}
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}

