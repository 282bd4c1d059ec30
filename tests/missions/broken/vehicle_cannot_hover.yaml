# expect: key=vehicle line=3
cfplan: 1
vehicle: {preset: cf21, mass: 0.2}
start: {position: [0, 0, 0.5]}
waypoints:
  - {id: a, position: [1, 0, 1]}

