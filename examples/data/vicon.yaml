# take_008_vicon.csv (Vicon): the capture-to-pool transform (the keys of a scene's capture: section,
# docs/sim-to-real.md). Written by tools/make_sample_data.py.
up: z
body: sailboat
rotation_deg: -90   # the capture's ground axes turned by this about up onto the pool's
offset_m: [0.5, 9.5]  # the pool position of the capture's origin
