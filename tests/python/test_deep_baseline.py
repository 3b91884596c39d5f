"""The deep baseline (examples/deep_baseline.py) in a smoke run: it trains, sails the suite's
seeds, and writes rows whose paired counts agree with the executor alone's own outcomes; the same
seed trains the same network."""

import csv
import os
import subprocess
import sys

import numpy as np
import pytest

import tacksim

torch = pytest.importorskip("torch")  # Debian's python3-torch (scripts/install-deps.sh)

SOURCE = os.environ.get("TACKSIM_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
EXAMPLE = os.path.join(SOURCE, "examples", "deep_baseline.py")
SUITE = os.path.join(SOURCE, "scenes", "suite")
sys.path.insert(0, os.path.join(SOURCE, "examples"))
import deep_baseline  # noqa: E402


def run(out, *scenes):
    r = subprocess.run([sys.executable, EXAMPLE, *scenes, "--steps", "1500", "--eval-seeds", "8", "--threads", "2",
                        "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    with open(os.path.join(out, "suite.csv")) as f:
        return list(csv.DictReader(f))


def test_the_rules_mask_the_moves_and_the_features_see_every_obstacle():
    m = deep_baseline.allowed(np.array([0.0, 2.0, 4.0]), np.array([4, 4, 4]))
    assert m.tolist() == [[True, True, False], [True, True, True], [False, False, True]]
    tacksim.set_search_path([os.path.dirname(os.path.abspath(SUITE))])
    scene = tacksim.load_scene(os.path.join(SUITE, "3_two_obstacles.yaml"))
    vec = tacksim.VecEnv(scene, 3, action="maze", observation="dict")
    obs, _ = vec.reset(seed=0)
    f = deep_baseline.features(obs)
    assert f.shape == (3, 14 + 5 * 2) and f.dtype == np.float32 and np.isfinite(f).all()


def test_a_smoke_run_writes_suite_rows_paired_with_the_executor_alone(tmp_path):
    scenes = [os.path.join(SUITE, "1_scenario3.yaml"), os.path.join(SUITE, "5_crossing.yaml")]
    rows = run(tmp_path / "a", *scenes)
    assert [r["scene"] for r in rows] == ["suite_scenario3", "suite_crossing"]
    tacksim.set_search_path([os.path.dirname(os.path.abspath(SUITE))])
    for r, f in zip(rows, scenes):
        assert r["policy"] == "dqn" and int(r["episodes"]) == 8
        scene = tacksim.load_scene(f)
        alone = tacksim.run_batch(scene, 8, 0, 2, policy=tacksim.empty_policy(scene))["outcome"]
        goals = round(float(r["goal_rate"]) * 8)
        assert int(r["goal_gained"]) - int(r["goal_lost"]) == goals - int((alone == "goal").sum())
        collisions = round(float(r["collision_rate"]) * 8)
        assert int(r["collision_added"]) - int(r["collision_removed"]) == collisions - int((alone == "collision").sum())
        assert float(r["goal_ci_lo"]) <= float(r["goal_rate"]) <= float(r["goal_ci_hi"])
    # training is deterministic: the same seed, the same rows (the time it took aside)
    again = run(tmp_path / "b", *scenes)
    strip = lambda rs: [{k: v for k, v in r.items() if k != "train_s"} for r in rs]  # noqa: E731
    assert strip(again) == strip(rows)
