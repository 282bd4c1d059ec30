# expect: key=waypoints line=5
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  []

