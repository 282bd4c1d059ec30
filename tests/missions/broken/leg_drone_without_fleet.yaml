# expect: key=legs[0].drone line=5
cfplan: 1
start: {position: [0, 0, 0.5]}
legs:
  - {id: l, drone: cf1, line: {from: [0, 0, 1], to: [1, 0, 1], speed: 0.5}}
