# Holds and yaw targets: a photo tour that stops at each viewpoint, turns to face the
# subject and hovers for the shot. Yaw crosses +-pi between two shots (unwrapped).
cfplan: 1
name: photo-tour
vehicle: {preset: cf21, mass: 0.032}   # mocap markers and a camera deck
limits: {velocity: 0.8, acceleration: 1.5, yaw_rate: 2.0}
workspace: {min: [-2.5, -2.5, 0], max: [2.5, 2.5, 2.5]}
start: {position: [0, -2, 0.4], yaw: 1.5708}
finish: {position: [0, -2, 0.4], yaw: 0}
waypoints:
  - {id: east,  position: [ 1.5,  0.0, 1.2], yaw:  3.1416, hold: 1.0}
  - {id: north, position: [ 0.0,  1.5, 1.5], yaw: -1.5708, hold: 1.0}
  - {id: west,  position: [-1.5,  0.0, 1.2], yaw:  0.0,    hold: 1.5}
  - {id: above, position: [ 0.0,  0.0, 2.0], hold: 0.5}
  - {id: south, position: [ 0.0, -1.0, 1.0], yaw:  3.0,    hold: 1.0}
  - {id: turn,  position: [ 0.5, -1.0, 1.0], yaw: -3.0,    hold: 0.5}
obstacles:
  - id: subject
    sphere: {center: [0, 0, 1.0], radius: 0.4}
  - id: crate
    mesh: meshes/crate.stl
    position: [1.5, 1.5, 0]
  - id: post
    mesh: meshes/pillar.ply
    position: [-1.8, 1.8, 0]
solver:
  order: as_given
output:
  directory: out/photo_tour
