# expect: key=legs[0].id line=7
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}
legs:
  - {id: a, line: {from: [0, 0, 1], to: [1, 0, 1], speed: 0.5}}
