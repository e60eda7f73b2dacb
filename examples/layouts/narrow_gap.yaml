# Local minimum 1: two obstacles side by side straight ahead, 0.3 m apart: the robot
# (~0.45 m wide on all fours) does not fit through the gap and must go round both.
robot: {pos: [0.0, 0.0], heading_deg: 0}
target: {pos: [2.6, 0.0], marker_id: 0}
obstacles:
  - {pos: [1.3, 0.3], size: [0.3, 0.3, 0.4], marker_id: 1}
  - {pos: [1.3, -0.3], size: [0.3, 0.3, 0.4], marker_id: 2}
