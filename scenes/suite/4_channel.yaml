# suite: a channel. Two booms across the pool at y = 5 m, from 0.2 m off each wall, leave a gap
# 1.6 m wide (x 3.2 to 4.8 m) that the boat must pass to reach the goal: of the coarse cells of
# row 5 only column 5 is clear of both. The coarse-to-fine block is around the first boom's
# centre, as the paper's method puts it: one block, around the first obstacle.
extends: ../scenario3_c2f.yaml
name: suite_channel
obstacles:
  - {shape: box, center_m: [1.7, 5.0], size_m: [3.0, 0.3], yaw_deg: 0}
  - {shape: box, center_m: [6.3, 5.0], size_m: [3.0, 0.3], yaw_deg: 0}
