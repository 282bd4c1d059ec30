# expect: key=obstacles[0].box.size line=7
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}
obstacles:
  - box: {center: [2, 0, 1], size: [1, 0, 1]}

