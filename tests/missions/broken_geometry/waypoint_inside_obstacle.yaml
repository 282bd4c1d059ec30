# expect: key=waypoints[0].position line=5
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: buried, position: [2, 0, 1]}
obstacles:
  - {id: crate, box: {center: [2, 0, 1], size: [1, 1, 1]}}
