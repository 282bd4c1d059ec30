# A fleet: three Crazyflies share one inspection of two shelves. The waypoints are split so
# that the last drone lands as early as possible; each drone's flight is certified alone and
# the fleet certified separated (ellipsoids 0.12 x 0.12 x 0.30 m against downwash, plus a
# margin). The shelf row is checked first (priority 1), the high corners after (priority 2).
cfplan: 1
name: fleet
limits: {velocity: 1.0, acceleration: 2.0}
workspace: {min: [-3, -3, 0], max: [3, 3, 2.5]}
fleet:
  separation: {radii: [0.12, 0.12, 0.30], margin: 0.05}
  drones:
    - {id: cf1, start: {position: [-1.0, -2.5, 0.3]}, group: 1}
    - {id: cf2, start: {position: [ 0.0, -2.5, 0.3]}, group: 1}
    - {id: cf3, start: {position: [ 1.0, -2.5, 0.3]}, group: 2}
waypoints:
  - {id: s1-low,  position: [-1.8, -0.5, 0.6]}
  - {id: s1-mid,  position: [-1.8,  0.5, 1.2]}
  - {id: s1-high, position: [-1.8,  1.5, 1.8]}
  - {id: s2-low,  position: [ 1.8, -0.5, 0.6]}
  - {id: s2-mid,  position: [ 1.8,  0.5, 1.2]}
  - {id: s2-high, position: [ 1.8,  1.5, 1.8]}
  - {id: aisle-a, position: [ 0.0, -0.5, 1.0]}
  - {id: aisle-b, position: [ 0.0,  1.0, 1.4]}
  - {id: door,    position: [ 0.0,  2.3, 1.0], drone: cf2}
  - {id: nw,      position: [-2.5,  2.5, 2.0], priority: 2}
  - {id: ne,      position: [ 2.5,  2.5, 2.0], priority: 2}
  - {id: top,     position: [ 0.0,  0.2, 2.2], priority: 2}
obstacles:
  - {id: shelf-west, box: {center: [-1.2, 0.5, 1.0], size: [0.4, 3.0, 2.0]}}
  - {id: shelf-east, box: {center: [ 1.2, 0.5, 1.0], size: [0.4, 3.0, 2.0]}}
output:
  directory: out/fleet
