# expect: key=legs[0].bezier.speed line=5
cfplan: 1
start: {position: [0, 0, 0.5]}
legs:
  - {id: b, bezier: {duration: 4, speed: 0.5, control_points: [[0,0,1],[1,0,1]]}}
