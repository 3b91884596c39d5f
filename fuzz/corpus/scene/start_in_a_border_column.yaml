# open wam: a uniform 3 m/s wind toward −y, no blowers, no gusts, no
# walls, no obstacles; the testbed's boat and control.
extends: testbed.yaml
name: open_water
pool: {width_m: 200, length_m: 200, walls: false}
wind:
  blowers: []
  ambient_mps: [0.0, -3.0, 0.0]
  