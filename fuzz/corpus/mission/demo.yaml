# The bundled default mission: a 6 x 6 x 3 m room with two tables (mesh files), a shelf
# along the back wall and a pillar between the two groups of waypoints. Ten priority-1
# points on the left half are flown before the ten priority-2 points on the right half,
# as in the thesis' warehouse figures. The flight starts and ends above the floor pad.
cfplan: 1
name: demo
vehicle: cf21
limits:
  velocity: 1.0
  acceleration: 2.0
  roll_pitch_rate: 6.0
  yaw_rate: 3.0
  tilt: 0.7
  motor_thrust_fraction: 1.0
workspace:
  min: [-3, -3, 0.0]
  max: [3, 3, 3.0]
clearance: 0.05
start:
  position: [0.0, -2.0, 0.3]   # hovering above the floor pad after take-off
  yaw: 0
finish: start
waypoints:
  # priority 1: the left half of the room
  - {id: l1,  position: [-2.4, -1.8, 1.0], priority: 1}
  - {id: l2,  position: [-2.2, -0.6, 1.4], priority: 1}
  - {id: l3,  position: [-1.5, -1.2, 0.8], priority: 1}
  - {id: l4,  position: [-0.8, -0.4, 1.2], priority: 1}
  - {id: l5,  position: [-2.3,  0.6, 1.6], priority: 1}
  - {id: l6,  position: [-1.6,  1.6, 1.2], priority: 1}   # above table-1
  - {id: l7,  position: [-0.9,  2.4, 1.0], priority: 1}
  - {id: l8,  position: [-2.5,  2.5, 0.6], priority: 1}
  - {id: l9,  position: [-0.7,  1.1, 1.8], priority: 1}
  - {id: l10, position: [-1.2,  0.2, 0.5], priority: 1}
  # priority 2: the right half of the room
  - {id: r1,  position: [ 0.9,  2.4, 1.0], priority: 2}
  - {id: r2,  position: [ 1.5,  1.5, 1.3], priority: 2}   # above table-2
  - {id: r3,  position: [ 2.4,  2.2, 0.7], priority: 2}
  - {id: r4,  position: [ 2.5,  0.9, 1.5], priority: 2}
  - {id: r5,  position: [ 1.2,  0.4, 0.9], priority: 2}
  - {id: r6,  position: [ 0.7,  1.2, 1.9], priority: 2}
  - {id: r7,  position: [ 2.2, -0.5, 1.1], priority: 2}
  - {id: r8,  position: [ 1.4, -1.1, 0.6], priority: 2}
  - {id: r9,  position: [ 2.5, -1.9, 1.3], priority: 2}
  - {id: r10, position: [ 0.8, -1.6, 1.6], priority: 2}
obstacles:
  - id: table-1
    mesh: meshes/table.stl
    position: [-1.6, 1.6, 0.0]
    rotation: [0, 0, 0.3]
  - id: table-2
    mesh: meshes/table.obj
    position: [1.5, 1.5, 0.0]
    rotation: [0, 0, -0.2]
  - id: shelf
    mesh: meshes/shelf.off
    position: [0.0, 2.75, 0.0]
  - id: pillar
    cylinder: {center: [0.0, 0.5, 1.5], radius: 0.25, height: 3.0}
solver:
  seed: 1
  order: optimize
  tsp: {time_limit: 2.0}
output:
  directory: out/demo
  formats: [poly4d, compressed, csv, json, header]
  memory_bytes: 4096
