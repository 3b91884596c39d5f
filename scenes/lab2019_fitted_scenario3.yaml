# the paper's scenario 3 (the obstacle, avoided coarse-to-fine) sailed by the boat and blowers
# fitted to the real logs of 2019-07-12 (lab2019_fitted.yaml, docs/calibration.md). lab2019 takes
# the obstacle away (its logs are position keeping); this puts testbed.yaml's back.
extends: lab2019_fitted.yaml
name: lab2019_fitted_scenario3
obstacles:
  - {shape: box, center_m: [4.0, 5.0], size_m: [0.4, 0.4], yaw_deg: 0}
policy: {mode: c2f}
