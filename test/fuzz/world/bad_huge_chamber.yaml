name: tiny
start: {position: [1.0, 0.0, 0.0]}
tunnels:
  - {points: [[0, 0, 0], [6, 0, 0]], width_m: 3.0, height_m: 2.5}
chambers:
  - {min: [-1e9, -1e9, -1e9], max: [1e9, 1e9, 1e9]}
