# expect: key= line=2
name: caféÿ
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}
