# A wall across the room with one 0.5 x 0.6 m window, 1.4 m beside the straight line from
# the start to the waypoint behind it. With the cf21's radius (0.07 m), the clearance and the
# routes' margin, the vehicle's centre has 16 x 26 cm in the window: the roadmap's samples
# rarely land there, so the passage search finds it (see RouteOptions in geometry/routes.hpp).
cfplan: 1
name: window
vehicle: cf21
workspace: {min: [-2, -2, 0], max: [2, 2, 3]}
clearance: 0.05
start: {position: [-1, -1.5, 1.0]}
finish: start
waypoints:
  - {id: behind, position: [-0.8, 1.5, 1.3]}
obstacles:
  - {id: wall-west,  box: {center: [-0.95, 0, 1.5],  size: [3.0, 0.1, 3.0]}}
  - {id: wall-east,  box: {center: [ 1.525, 0, 1.5], size: [0.95, 0.1, 3.0]}}
  - {id: sill,       box: {center: [ 0.8, 0, 0.6],   size: [0.5, 0.1, 1.2]}}
  - {id: lintel,     box: {center: [ 0.8, 0, 2.4],   size: [0.5, 0.1, 1.2]}}
output:
  directory: out/window
