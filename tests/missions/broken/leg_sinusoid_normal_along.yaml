# expect: key=legs[0].sinusoid.normal line=5
cfplan: 1
start: {position: [0, 0, 0.5]}
legs:
  - {id: s, sinusoid: {from: [0, 0, 1], to: [2, 0, 1], amplitude: 0.2, wavelength: 1, speed: 0.5, normal: [1, 0, 0]}}
