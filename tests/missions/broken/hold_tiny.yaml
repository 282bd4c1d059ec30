# expect: key=waypoints[0].hold line=5
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1], hold: 1.0e-300}
