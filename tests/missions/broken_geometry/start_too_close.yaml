# expect: key=start.position line=3
cfplan: 1
start: {position: [0, 0, 1]}
waypoints:
  - {id: a, position: [2, 0, 1]}
obstacles:
  - {id: post, cylinder: {center: [0.15, 0, 1], radius: 0.05, height: 2}}
