# expect: key=obstacles[0].mesh line=7
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}
obstacles:
  - mesh: no_such_file.stl

