# the paper's scenario 2: the obstacle, avoided with the coarse maze only.
extends: testbed.yaml
name: scenario2_coarse
policy: {mode: coarse}
