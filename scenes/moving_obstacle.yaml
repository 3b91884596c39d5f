# scenario 3 with its obstacle an agent that moves: a buoy towed back and forth across the pool
# through the obstacle's place at 0.25 m/s, so that it crosses the boat's course up the pool.
extends: scenario3_c2f.yaml
name: moving_obstacle
obstacles:
  - shape: cylinder
    center_m: [4.0, 5.0]
    radius_m: 0.2
    motion: {kind: path, speed_mps: 0.25, waypoints_m: [6.5, 5.0, 1.5, 5.0], repeat: back_and_forth}
