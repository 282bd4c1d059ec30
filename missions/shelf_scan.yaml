# Legs: shapes flown as given, ordered with the waypoints. Orbit the pillar twice facing
# it (photos), then scan the shelf along the back wall at 0.4 m/s, with two waypoints
# before and one after. The orbit and the scan join the transitions at rest.
cfplan: 1
name: shelf_scan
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
  position: [0.0, -2.0, 0.3]
  yaw: 0
finish: start
waypoints:
  - {id: door,   position: [-2.0, -2.0, 1.0], priority: 1}
  - {id: corner, position: [-2.2, 0.0, 1.2], priority: 1}
  - {id: exit,   position: [2.0, -1.5, 1.0], priority: 3}
legs:
  - id: orbit-pillar
    priority: 1
    orbit: {center: [0.0, 0.5, 1.2], radius: 0.8, turns: 2, speed: 0.5, yaw: facing_center}
  - id: scan-shelf
    priority: 2
    line: {from: [-2.0, 2.0, 1.0], to: [2.0, 2.0, 1.0], speed: 0.4, yaw: 1.5708}
obstacles:
  - id: shelf
    mesh: meshes/shelf.off
    position: [0.0, 2.75, 0.0]
  - id: pillar
    cylinder: {center: [0.0, 0.5, 1.5], radius: 0.25, height: 3.0}
solver:
  seed: 1
  tsp: {time_limit: 2.0}
output:
  directory: out/shelf_scan
  formats: [poly4d, compressed, csv, json, header, report]
  memory_bytes: 4096
