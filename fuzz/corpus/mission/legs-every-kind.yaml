cfplan: 1
start: {position: [0, 0, 0.5]}
legs:
  - {id: l, line: {from: [0, 0, 1], to: [1, 0, 1], speed: 0.5, yaw: 0.2}}
  - {id: o, priority: 2, direction: fixed, orbit: {center: [1, 1, 1], radius: 0.5, turns: -1.5, speed: 0.5, start_angle: 1, yaw: tangent}}
  - {id: f, figure8: {center: [0, 1, 1], size: 1, period: 6, turns: 2, yaw: 0.1}}
  - {id: s, sinusoid: {from: [0, 0, 1], to: [2, 0, 1], amplitude: 0.2, wavelength: 1, speed: 0.5, normal: [0, 0, 1]}}
  - {id: b, bezier: {speed: 0.5, control_points: [[0, 0, 1], [1, 1, 1], [2, 0, 1.5]]}}
