# A forest of pillars: eight waypoints among 18 pillars (0.2 m radius, floor to ceiling) in a
# 10 x 8 x 3 m room, ordered by the priority TSP over the routes around them, from a pad on
# the floor and back. The short pieces where a route bends round a pillar are what the
# compressed table's millimetres make hard: it holds a flight of its own, slowed for them,
# while poly4d, csv, json and the header fly the faster one.
cfplan: 1
name: forest
vehicle: cf21
limits: {velocity: 1.5, acceleration: 2.5}
workspace: {min: [0, 0, 0], max: [10, 8, 3]}
start: {position: [0.5, 0.5, 0]}
waypoints:
  - {id: w0, position: [9, 7, 1.2]}
  - {id: w1, position: [1.5, 6.5, 1]}
  - {id: w2, position: [8.5, 1.2, 1.5]}
  - {id: w3, position: [5, 4, 1.8]}
  - {id: w4, position: [2, 3, 1.2]}
  - {id: w5, position: [7, 6, 0.9]}
  - {id: w6, position: [4, 1, 1.4]}
  - {id: w7, position: [6, 2.5, 1.1]}
obstacles:
  - {id: p0, cylinder: {center: [0.84, 1.03, 1.5], radius: 0.2, height: 3}}
  - {id: p1, cylinder: {center: [0.92, 3.06, 1.5], radius: 0.2, height: 3}}
  - {id: p2, cylinder: {center: [1.08, 4.74, 1.5], radius: 0.2, height: 3}}
  - {id: p3, cylinder: {center: [0.71, 7.20, 1.5], radius: 0.2, height: 3}}
  - {id: p4, cylinder: {center: [2.86, 0.84, 1.5], radius: 0.2, height: 3}}
  - {id: p5, cylinder: {center: [3.30, 2.98, 1.5], radius: 0.2, height: 3}}
  - {id: p6, cylinder: {center: [3.20, 4.99, 1.5], radius: 0.2, height: 3}}
  - {id: p7, cylinder: {center: [3.08, 6.79, 1.5], radius: 0.2, height: 3}}
  - {id: p8, cylinder: {center: [5.08, 1.22, 1.5], radius: 0.2, height: 3}}
  - {id: p9, cylinder: {center: [5.01, 3.14, 1.5], radius: 0.2, height: 3}}
  - {id: p10, cylinder: {center: [5.10, 4.74, 1.5], radius: 0.2, height: 3}}
  - {id: p11, cylinder: {center: [5.15, 7.05, 1.5], radius: 0.2, height: 3}}
  - {id: p12, cylinder: {center: [6.88, 0.72, 1.5], radius: 0.2, height: 3}}
  - {id: p13, cylinder: {center: [7.22, 2.98, 1.5], radius: 0.2, height: 3}}
  - {id: p14, cylinder: {center: [7.13, 5.23, 1.5], radius: 0.2, height: 3}}
  - {id: p15, cylinder: {center: [7.13, 7.25, 1.5], radius: 0.2, height: 3}}
  - {id: p16, cylinder: {center: [8.97, 3.26, 1.5], radius: 0.2, height: 3}}
  - {id: p17, cylinder: {center: [9.23, 4.76, 1.5], radius: 0.2, height: 3}}
solver: {seed: 1}
