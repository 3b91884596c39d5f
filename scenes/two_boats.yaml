# two boats in one pool: scenario 3's boat and a second one started at the right-hand side of
# the pool, sent to the goal on the left, so that their tacks up the pool cross. Both are sailed
# by the scene's policy (coarse-to-fine, trained for each boat's start and goal). tacksim fleet.
extends: scenario3_c2f.yaml
name: two_boats
boats:
  - start: {position_m: [6.2, 0.8], heading_deg: 135}
    goal: {position_m: [3.3, 9.5]}
