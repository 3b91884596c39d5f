# the testbed's retrofitted RC sailboat: 0.465 m hull, keel fin with a lead bulb, one servo on the
# rudder and one on the sheet. Hull frame: origin midship on the keel line, x forward, y to
# port, z up. Why each value: docs/physics.md.
name: testbed
hull:
  length_m: 0.465
  beam_m: 0.11
  depth_m: 0.07
  wetted_area_m2: 0.045
  form_factor: 0.2
  wave_coeff: 0.007
  wave_exponent: 4
  lateral_area_m2: 0.012
  crossflow_cd: 1.0
  heave_damping_nspm: 10
  roll_damping_nms: 0.06
  pitch_damping_nms: 0.3
  yaw_damping_nms: 0.01
  columns_long: 16
  columns_lat: 4
hull_mass_kg: 0.32
hull_cog_z_m: 0.05
keel: {area_m2: 0.02, aspect_ratio: 2.0, stall_deg: 14, stall_width_deg: 3, cd0: 0.02, cd90: 1.2, efficiency: 0.9}
keel_x_m: 0.0
fin_depth_m: 0.20
fin_mass_kg: 0.04
bulb_mass_kg: 0.55
bulb_length_m: 0.10
bulb_radius_m: 0.013
appendage_volume_m3: 6.0e-5
rudder: {area_m2: 0.015, aspect_ratio: 2.0, stall_deg: 15, stall_width_deg: 3, cd0: 0.02, cd90: 1.2, efficiency: 0.9}
rudder_cp_m: [-0.21, 0.0, -0.04]
sail: {area_m2: 0.2, aspect_ratio: 2.2, stall_deg: 28, stall_width_deg: 6, cd0: 0.10, cd90: 1.3, efficiency: 0.75, luff_deg: 12}
mast_m: [0.06, 0.0, 0.07]
sail_ce_height_m: 0.30
sail_ce_aft_m: 0.13
windage_cda_m2: 0.015
windage_center_m: [-0.03, 0.0, 0.2]
inertia_scale: 1.0
