# suite: a moving obstacle agent crossing the boat's course: scenes/moving_obstacle.yaml (a buoy
# towed back and forth across the pool at 0.25 m/s through the middle).
extends: ../moving_obstacle.yaml
name: suite_crossing
