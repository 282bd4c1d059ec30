# expect: key=vehicle.inertia line=3
cfplan: 1
vehicle: {preset: cf21, inertia: [1.6e-5, 1.6e-5]}
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}

