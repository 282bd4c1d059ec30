# expect: key=legs[0].bezier.control_points line=5
cfplan: 1
start: {position: [0, 0, 0.5]}
legs:
  - {id: b, bezier: {duration: 4, control_points: [[0,0,1],[1,0,1],[2,0,1],[3,0,1],[4,0,1],[5,0,1],[6,0,1],[7,0,1],[8,0,1]]}}
