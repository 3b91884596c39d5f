# A validation campaign over the sample takes (tacksim validate examples/data/campaign.yaml
# --out DIR). Paths are relative to this file. Written by tools/make_sample_data.py.
defaults: {scene: ../../scenes/scenario3_c2f.yaml, commands_offset_s: 100}
runs:
  - {name: take_007, real: take_007.csv, transform: mocap.yaml, commands: servo_007.csv, seed: 7}
  - {name: take_008, real: take_008_vicon.csv, transform: vicon.yaml, commands: servo_008.csv, seed: 8}
  - {name: take_007_other_gusts, real: take_007.csv, transform: mocap.yaml, commands: servo_007.csv, seed: 1}
