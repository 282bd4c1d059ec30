# expect: key=solver.trajectory.time_limit line=6
cfplan: 1
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}
solver: {trajectory: {time_limit: 1.0e-300}}
