# take_007.csv (Motive): the capture-to-pool transform (the keys of a scene's capture: section,
# docs/sim-to-real.md). Written by tools/make_sample_data.py.
up: y
body: boat
rotation_deg: 30   # the capture's ground axes turned by this about up onto the pool's
offset_m: [4, 5]  # the pool position of the capture's origin
