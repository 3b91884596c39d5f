defaults: {scene: ../../scenes/scenario3_c2f.yaml, commands_offset_s: .nan, max_gap_s: 1e9, seed: 99999999999999999999}
runs:
  - {name: x, real: take_007.csv, transform: mocap.yaml, commands: servo_007.csv, max_shift_s: -1}
