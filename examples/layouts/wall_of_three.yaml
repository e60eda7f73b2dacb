# Local minimum 2: a row of three obstacles across the way (gaps of 0.2 m, too narrow).
robot: {pos: [0.0, 0.0], heading_deg: 0}
target: {pos: [2.7, 0.0], marker_id: 0}
obstacles:
  - {pos: [1.3, -0.5], size: [0.3, 0.3, 0.4], marker_id: 1}
  - {pos: [1.3, 0.0], size: [0.3, 0.3, 0.4], marker_id: 2}
  - {pos: [1.3, 0.5], size: [0.3, 0.3, 0.4], marker_id: 3}
