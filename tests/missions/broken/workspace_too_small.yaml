# expect: key=workspace line=5
# 20 cm between floor and ceiling: less than twice radius + clearance (2 x 0.12 m).
cfplan: 1
workspace:
  min: [-2, -2, 0]
  max: [2, 2, 0.2]
start: {position: [0, 0, 0.1]}
waypoints:
  - {id: a, position: [1, 0, 0.1]}
