# Two boxes leave a 0.4 m gap; the waypoint behind them can only be reached through it
# (or over the top, which the workspace ceiling forbids).
cfplan: 1
name: narrow-gap
vehicle: cf21
workspace: {min: [-2, -2, 0], max: [2, 2, 1.6]}
clearance: 0.05
start: {position: [0, -1.5, 0.5]}
finish: start
waypoints:
  - {id: behind, position: [0, 1.5, 0.8]}
obstacles:
  - {id: left-wall,  box: {center: [-1.1, 0, 0.8], size: [1.8, 0.2, 1.6]}}
  - {id: right-wall, box: {center: [ 1.1, 0, 0.8], size: [1.8, 0.2, 1.6]}}
output:
  directory: out/narrow_gap
