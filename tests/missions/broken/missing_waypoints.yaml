# expect: key=waypoints line=2
cfplan: 1
start: {position: [0, 0, 0.5]}

