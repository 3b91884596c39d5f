# suite: the channel again with its gap on the maze's grid. The first channel (4_channel) cannot be
# passed in the grid game: its one clear cell of row 5 is entered by an up, and the tack the rules
# then ask for ends on a boom. Here the booms (x 0.2 to 3.55 m and 5.18 to 7.8 m, at y = 5 m) leave
# a gap of 1.63 m, about the first one's, that clears coarse columns 5 and 6 (x 3.64 to 5.09 m), so
# that a tack from one clear cell to the other and then an up pass it. Added after the first
# channel's figures, to tell the grid game's dead end from the boat's.
extends: ../scenario3_c2f.yaml
name: suite_channel_aligned
obstacles:
  - {shape: box, center_m: [1.875, 5.0], size_m: [3.35, 0.3], yaw_deg: 0}
  - {shape: box, center_m: [6.49, 5.0], size_m: [2.62, 0.3], yaw_deg: 0}
