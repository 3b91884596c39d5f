# the paper's scenario 1: the testbed without the obstacle (the control group).
extends: testbed.yaml
name: scenario1_open
obstacles: []
