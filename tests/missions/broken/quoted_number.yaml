# expect: key=waypoints[0].yaw line=5
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1], yaw: "1.57"}

