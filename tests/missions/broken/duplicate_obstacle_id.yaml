# expect: key=obstacles[1].id line=8
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}
obstacles:
  - {id: crate, sphere: {center: [2, 0, 1], radius: 0.2}}
  - {id: crate, sphere: {center: [3, 0, 1], radius: 0.2}}

