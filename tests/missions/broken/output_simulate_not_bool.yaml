# expect: key=output.simulate line=6
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}
output: {simulate: "yes"}
