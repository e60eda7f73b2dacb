# The issue's example room: one obstacle a little off the straight way to the toy.
robot: {pos: [0.0, 0.0], heading_deg: 0}          # world frame, m; the root link above the hips
target: {pos: [2.5, 0.3], marker_id: 0}           # the toy (default size 0.2 x 0.2 x 0.25 m)
obstacles:                                        # boxes, full size in m, each ArUco-marked
  - {pos: [1.2, 0.1], size: [0.3, 0.3, 0.4], marker_id: 1}
