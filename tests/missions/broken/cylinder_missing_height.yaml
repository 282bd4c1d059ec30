# expect: key=obstacles[0].cylinder.height line=7
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}
obstacles:
  - cylinder: {center: [2, 0, 1], radius: 0.2}

