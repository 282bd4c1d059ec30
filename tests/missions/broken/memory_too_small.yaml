# expect: key=output.memory_bytes line=6
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}
output: {memory_bytes: 100}

