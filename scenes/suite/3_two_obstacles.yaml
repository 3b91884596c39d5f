# suite: two boxes, the paper's in the middle and a second two coarse rows above it and two
# columns to the left (the middle of column 3, row 7); the coarse-to-fine block is the first's,
# the second is a coarse obstacle cell.
extends: ../scenario3_c2f.yaml
name: suite_two_obstacles
obstacles:
  - {shape: box, center_m: [4.0, 5.0], size_m: [0.4, 0.4], yaw_deg: 0}
  - {shape: box, center_m: [2.55, 6.8], size_m: [0.4, 0.4], yaw_deg: 0}
