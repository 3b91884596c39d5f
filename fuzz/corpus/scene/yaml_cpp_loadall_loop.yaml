# open water blowers, no gusts, nocontrol.
, walls: false}
wind:
  blowers: []
  ambient_mps: [0.0, -3.0, 0.0]
  gusts: {enabled: f}ob
salestacles: []
start: {position_m: [100, 100], heading_deg:}
obstacles: []
start: {position_m: [100, 100], heading 100], heading_deg:}
obstacles: []
start: {position_m: [100, 100], heading_deg: 45}
goal: {position_m: [100, 190]}
