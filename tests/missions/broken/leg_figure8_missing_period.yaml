# expect: key=legs[0].figure8.period line=5
cfplan: 1
start: {position: [0, 0, 0.5]}
legs:
  - {id: f, figure8: {center: [1, 0, 1], size: 1}}
