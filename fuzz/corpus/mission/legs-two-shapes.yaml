# expect: key=legs[0] line=5
cfplan: 1
start: {position: [0, 0, 0.5]}
legs:
  - {id: o, line: {from: [0, 0, 1], to: [1, 0, 1], speed: 0.5}, orbit: {center: [1, 0, 1], radius: 0.5, speed: 0.5}}
