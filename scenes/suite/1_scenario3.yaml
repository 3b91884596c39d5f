# suite: the paper's scenario 3 as it is (one 0.4 m box in the middle of the pool, coarse-to-fine).
extends: ../scenario3_c2f.yaml
name: suite_scenario3
