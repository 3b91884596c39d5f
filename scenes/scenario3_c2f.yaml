# the paper's scenario 3: the obstacle, avoided with the coarse-to-fine scheme.
extends: testbed.yaml
name: scenario3_c2f
policy: {mode: c2f}
