# suite: scenario 3 with its box moved off the pool's centre line, two coarse columns toward the
# start's side (x 2.55 m: the middle of coarse column 3, the start's column plus one).
extends: ../scenario3_c2f.yaml
name: suite_off_centre
obstacles:
  - {shape: box, center_m: [2.55, 5.0], size_m: [0.4, 0.4], yaw_deg: 0}
