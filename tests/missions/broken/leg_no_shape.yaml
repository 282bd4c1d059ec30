# expect: key=legs[0] line=5
cfplan: 1
start: {position: [0, 0, 0.5]}
legs:
  - {id: o, priority: 1}
