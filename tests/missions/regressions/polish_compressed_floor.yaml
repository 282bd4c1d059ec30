# scripts/sweep.py --seed 11, mission 8: a polished flight whose compressed table rounded below
# the floor replaced the certified one, and solve exited 3. The polish may only win when its
# tables certify.
cfplan: 1
name: polish_compressed_floor
limits: {velocity: 3, acceleration: 2, tilt: 0.4, yaw_rate: 3}
workspace: {min: [-4.0, -4.0, 0], max: [4.0, 4.0, 3.0]}
start: {position: [0, 0, 0.0], yaw: -1.224}
finish: {position: [2.961, 1.717, 0.0]}
waypoints:
  - {id: w0, position: [-1.425, 2.317, 2.648], priority: 1}
  - {id: w1, position: [-2.061, 2.984, 2.879], priority: 2, hold: 0.5}
  - {id: w2, position: [0.360, 1.255, 2.821], priority: 3}
  - {id: w3, position: [2.972, -1.050, 1.638], priority: 1}
  - {id: w4, position: [-0.627, -3.019, 0.215], priority: 2, hold: 0.5}
  - {id: w5, position: [0.607, -0.375, 0.888], priority: 3, hold: 0.5}
  - {id: w6, position: [0.589, -0.390, 0.894], priority: 1, yaw: 1.192}
  - {id: w7, position: [-0.361, -1.490, 0.973], priority: 2, yaw: 1.715}
  - {id: w8, position: [-2.378, 2.872, 2.078], priority: 3, yaw: -1.142}
  - {id: w9, position: [-3.872, 1.083, 2.094], priority: 1}
  - {id: w10, position: [-3.737, 1.226, 2.124], priority: 2}
  - {id: w11, position: [-1.809, -0.637, 2.637], priority: 3}
  - {id: w12, position: [-0.679, -2.645, 2.585], priority: 1, yaw: 1.185}
  - {id: w13, position: [0.011, -1.636, 0.820], priority: 2}
  - {id: w14, position: [0.016, -1.493, 0.899], priority: 3, yaw: -1.699, hold: 0.5}
  - {id: w15, position: [-0.298, -3.390, 2.751], priority: 1, yaw: 2.526, hold: 0.5}
  - {id: w16, position: [0.298, -0.612, 1.706], priority: 2, yaw: 3.028}
  - {id: w17, position: [0.368, -0.754, 1.764], priority: 3, yaw: 2.467}
  - {id: w18, position: [0.679, -3.879, 2.675], priority: 1, yaw: -2.703}
  - {id: w19, position: [-1.434, -0.132, 0.121], priority: 2, yaw: 2.028}
  - {id: w20, position: [1.955, 0.253, 1.782], priority: 3, hold: 0.5}
  - {id: w21, position: [1.348, 0.383, 0.768], priority: 1}
  - {id: w22, position: [1.361, 0.488, 0.789], priority: 2, yaw: -1.844}
  - {id: w23, position: [1.345, 0.603, 0.754], priority: 3}
  - {id: w24, position: [0.030, 1.785, 2.570], priority: 1, yaw: -2.391}
  - {id: w25, position: [0.636, 1.778, 1.870], priority: 2, yaw: -0.463}
  - {id: w26, position: [1.908, 2.246, 2.296], priority: 3}
  - {id: w27, position: [-0.969, -2.015, 1.491], priority: 1}
  - {id: w28, position: [-1.474, -0.265, 2.096], priority: 2}
  - {id: w29, position: [-1.397, -0.235, 2.023], priority: 3}
  - {id: w30, position: [-3.879, -0.721, 1.577], priority: 1, yaw: 0.348}
  - {id: w31, position: [3.773, 1.439, 2.151], priority: 2}
  - {id: w32, position: [3.659, 1.545, 2.135], priority: 3, yaw: -1.691}
  - {id: w33, position: [3.385, -2.253, 0.481], priority: 1}
  - {id: w34, position: [0.539, 3.296, 2.653], priority: 2}
  - {id: w35, position: [3.484, -2.293, 1.136], priority: 3, yaw: -0.506}
  - {id: w36, position: [2.433, -0.158, 1.201], priority: 1}
  - {id: w37, position: [-0.078, 1.013, 0.545], priority: 2}
  - {id: w38, position: [-3.623, -1.788, 2.846], priority: 3}
  - {id: w39, position: [0.097, 0.539, 1.948], priority: 1, yaw: -2.459, hold: 0.5}
  - {id: w40, position: [2.215, -2.903, 0.723], priority: 2, hold: 0.5}
  - {id: w41, position: [2.711, -0.401, 2.564], priority: 3}
  - {id: w42, position: [1.354, -1.582, 1.824], priority: 1}
  - {id: w43, position: [-2.979, -2.332, 1.232], priority: 2}
  - {id: w44, position: [0.385, -1.489, 1.355], priority: 3}
output: {formats: [poly4d, compressed, json]}
