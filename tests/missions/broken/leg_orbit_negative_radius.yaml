# expect: key=legs[0].orbit.radius line=5
cfplan: 1
start: {position: [0, 0, 0.5]}
legs:
  - {id: o, orbit: {center: [1, 0, 1], radius: -0.5, speed: 0.5}}
