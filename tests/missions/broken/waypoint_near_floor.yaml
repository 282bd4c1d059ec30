# expect: key=waypoints[1].position line=8
# The floor is a surface: a 7 cm vehicle with 5 cm clearance needs 12 cm above it.
cfplan: 1
workspace: {min: [-2, -2, 0], max: [2, 2, 2.5]}
start: {position: [0, 0, 0]}
waypoints:
  - {id: a, position: [1, 0, 1]}
  - {id: low, position: [1, 1, 0.05]}
