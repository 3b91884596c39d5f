# the testbed pool as the real logs of 2019-07-12 saw it (../shared/real-logs/README.md): the same
# pool and blowers, no obstacle (position-keeping runs), and the capture section that reads the
# lab's own 10 Hz CSV logs (t,x,y,yaw,roll,rudder,sail) with no other flag:
#   tacksim replay LOG.csv --scene scenes/lab2019.yaml --out DIR
# The boat and the blowers' speed are the testbed's defaults, not fitted to these logs.
extends: testbed.yaml
name: lab2019
obstacles: []
capture:
  # x, y: metres in the pool frame already (the lab converted them from motion capture).
  columns: {t: t, x: x, y: y}
  time_scale: 1        # t is in seconds
  scale: 1
  offset_m: [0, 0]     # the README suspects an offset of some centimetres; not known, not guessed
  # yaw: radians CCW from the pool's +x, from the on-board compass.
  heading: pose
  yaw: {column: yaw, sign: 1, scale: 1, offset_deg: 0}
  # rudder: radians, clamped to ±45°; a positive command turns the boat clockwise, tacksim's the
  # other way.
  rudder: {column: rudder, sign: -1, scale: 1, offset_deg: 0}
  # sail: the sheet (boom-limit) command in radians, taken as tacksim's sheet command.
  sheet: {column: sail, sign: 1, scale: 1, offset_deg: 0}
