#set wind.blowers[0].speed_mps=3
#set start.heading_deg=60
extends: scenario3_c2f.yaml
obstacles: [{shape: cylinder, center_m: [4, 5], radius_m: 0.3}]
boat: {file: boats/testbed.yaml, inertia_scale: 2}
