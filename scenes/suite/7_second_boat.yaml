# suite: a second boat on a collision course: scenario 3, and a boat released on a beam reach
# from the right-hand wall across the lower pool, holding its heading, to where the first boat's
# first tack takes it (alone, the two meet in about four runs of five). The first boat's executor
# sees it (fleet.see_boats). tacksim suite sails the first boat with each policy; the second
# holds on.
extends: ../scenario3_c2f.yaml
name: suite_second_boat
boats:
  - start: {position_m: [7.2, 2.6], heading_deg: 180}
    goal: {position_m: [1.0, 9.5]}
    controller: hold_heading
fleet:
  see_boats: true
