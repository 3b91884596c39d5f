# the default scene: the 8 m × 10 m testbed pool with eight blowers on the top wall blowing
# toward −y, gusts on, one 0.4 m square obstacle near the centre, start bottom-left, goal top
# centre. Pool frame: origin at the bottom-left corner, x across, y along, z up, water at z = 0.
name: testbed
pool:
  width_m: 8.0
  length_m: 10.0
  walls: true
  wall_height_m: 0.3
  wall_thickness_m: 0.1
wind:
  blowers:   # a row of eight 0.6 m fans 1 m apart: their jets merge before mid-pool
    - {position_m: [0.5, 10.2, 0.35], direction_deg: -90, speed_mps: 2.5, diameter_m: 0.6}
    - {position_m: [1.5, 10.2, 0.35], direction_deg: -90, speed_mps: 2.5, diameter_m: 0.6}
    - {position_m: [2.5, 10.2, 0.35], direction_deg: -90, speed_mps: 2.5, diameter_m: 0.6}
    - {position_m: [3.5, 10.2, 0.35], direction_deg: -90, speed_mps: 2.5, diameter_m: 0.6}
    - {position_m: [4.5, 10.2, 0.35], direction_deg: -90, speed_mps: 2.5, diameter_m: 0.6}
    - {position_m: [5.5, 10.2, 0.35], direction_deg: -90, speed_mps: 2.5, diameter_m: 0.6}
    - {position_m: [6.5, 10.2, 0.35], direction_deg: -90, speed_mps: 2.5, diameter_m: 0.6}
    - {position_m: [7.5, 10.2, 0.35], direction_deg: -90, speed_mps: 2.5, diameter_m: 0.6}
  ambient_mps: [0.0, 0.0, 0.0]
  gusts:
    enabled: true
    sigma_mps: 0.25
    tau_s: 2.0
    direction_sigma_deg: 4
    direction_tau_s: 3.0
    blower_jitter_frac: 0.04
    blower_jitter_tau_s: 1.5
    update_hz: 24   # drawn 24 times a second (exact OU steps), held in between
current:
  uniform_mps: [0.0, 0.0, 0.0]
  wind_drift_factor: 0.0
obstacles:
  - {shape: box, center_m: [4.0, 5.0], size_m: [0.4, 0.4], yaw_deg: 0}
start:
  position_m: [1.8, 0.8]   # the maze's bottom-left free cell (col 2, row 0)
  heading_deg: 45     # close-hauled, toward +x
  speed_mps: 0.3   # released with way on, as the operator pushes the boat off
goal:
  position_m: [4.0, 9.5]
  radius_m: 0.2
boat:
  file: boats/testbed.yaml
sensors:
  mocap: {rate_hz: 120, latency_s: 0.02, noise_m: 0.002, yaw_noise_deg: 0.5}
control:
  rate_hz: 10
  latency_s: 0.08
  upwind_deg: 90     # the blowers' wind comes from +y
  no_go_deg: 45
  # the executor's tacking rules and the helm's tack manoeuvre (docs/closed-loop.md)
  lookahead_moves: 3
  tack_margin_deg: 30
  lookout_m: 0.8
  clearance_m: 0.25
  tack_clearance_m: 0.6
  tack: {enabled: true, bear_away_deg: 20, fill_speed_mps: 0.2, max_s: 8, sternway_mps: 0.03, ease_deg: 0, speed_window_s: 0.3}
  pid: {kp: 0.5, ki: 0.2, kd: 0.1, integral_limit: 4.0}
  rudder: {max_deg: 45, rate_deg_s: 360}
  sail: {max_deg: 90, rate_deg_s: 90}
  trim: {target_aoa_deg: 15, sheet_min_deg: 20, sheet_max_deg: 85}
physics:
  rate_hz: 240
  gravity_mps2: 9.81
  air_density_kgm3: 1.2
  water_density_kgm3: 1000
  water_viscosity_m2ps: 1.0e-6
  max_speed_mps: 20
episode:
  timeout_s: 120
  goal_approach_s: 10
  log_rate_hz: 40
policy:
  mode: c2f          # coarse (scenario 2) or c2f (scenario 3); no obstacle is scenario 1
  alpha: 1.0
  gamma: 0.9
  greedy: 0.9        # probability of the greedy action while training
  episodes: 500
  seed: 0
  max_steps: 1000
  maze: {cols: 11, rows: 11, border_cols: 2, goal_rewards: [0.1, 0.2, 0.5, 1.0, 0.5, 0.2, 0.1], max_tacks: 4, max_tacks_fine: 2}
# how the pool's motion capture maps onto the pool, for real logs (docs/sim-to-real.md); these are
# the defaults: each format's own up axis, the units its file names, the first rigid body.
capture:
  {up: auto, pool_x: auto, pool_y: auto, forward: x, body: "", scale: 0, rotation_deg: 0, offset_m: [0, 0],
   columns: {t: t, x: x, y: y}, time_scale: 1, heading: pose,
   yaw: {column: yaw, sign: 1, scale: 1, offset_deg: 0},
   rudder: {column: rudder, sign: 1, scale: 1, offset_deg: 0},
   sheet: {column: sheet, sign: 1, scale: 1, offset_deg: 0}}
