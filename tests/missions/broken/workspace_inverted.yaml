# expect: key=workspace.max line=3
cfplan: 1
workspace: {min: [-1, -1, 0], max: [1, -2, 2]}
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}

