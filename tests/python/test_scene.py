"""Scenes, policies and batches from Python: the command's results and the command's errors."""

import json
import os
import stat

import numpy as np
import pytest

import tacksim
from conftest import SOURCE, TESTBED, tacksim_cli


def test_a_loaded_scene_is_the_command_s_scene(tmp_path):
    scene = tacksim.load_scene(TESTBED, {"wind.blowers[1].speed_mps": 3.5, "pool.walls": True})
    assert scene.name == "testbed" and scene.physics_hz == 240 and scene.control_hz == 10
    assert json.loads(scene.to_json())["wind"]["blowers"][1]["speed_mps"] == 3.5
    # hold sets the timeout and the start heading: those of the scene here, so the scene is the same.
    tacksim_cli("hold", TESTBED, "--heading-deg", "45", "--duration-s", "120", "--set", "wind.blowers[1].speed_mps=3.5",
                "--out", str(tmp_path))
    with open(tmp_path / "summary.json") as f:
        assert json.load(f)["scene_sha256"] == scene.sha256
    assert tacksim.load_scene(TESTBED, ["wind.blowers[1].speed_mps=3.5"]).sha256 == scene.sha256


@pytest.mark.parametrize("text,override", [
    ("name: x\npool:\n  width_m: -3\n", None),
    ("name: x\npool:\n  widht_m: 3\n", None),
    ("name: x\n", "goal.radius_m=abc"),
])
def test_errors_carry_the_command_s_text(tmp_path, text, override):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    sets = [override] if override else []
    with pytest.raises(tacksim.InputError) as err:
        tacksim.load_scene(str(path), sets)
    assert isinstance(err.value, ValueError)
    args = ["hold", str(path), "--heading-deg", "0", "--out", str(tmp_path / "o")]
    for s in sets:
        args += ["--set", s]
    p = tacksim_cli(*args, check=False)
    assert p.returncode == 2
    assert str(err.value) in p.stderr
    assert str(err.value).startswith("--set goal.radius_m" if override else str(path) + ":")
    with pytest.raises(tacksim.InputError, match="cannot read"):
        tacksim.load_scene(str(tmp_path / "missing.yaml"))


def test_train_is_tacksim_train_and_tables_round_trip(tmp_path):
    scene = tacksim.load_scene(TESTBED)
    policy = tacksim.train(scene)
    policy.save(str(tmp_path / "py.yaml"))
    tacksim_cli("train", TESTBED, "--out", str(tmp_path / "cli.yaml"))
    assert (tmp_path / "py.yaml").read_bytes() == (tmp_path / "cli.yaml").read_bytes()
    back = tacksim.load_policy(scene, str(tmp_path / "cli.yaml"))
    assert np.array_equal(back.coarse, policy.coarse) and np.array_equal(back.fine, policy.fine)
    cols, rows, fine_cols, fine_rows = scene.maze_shape
    assert policy.coarse.shape == (cols, rows, scene.max_tacks + 1, 3)
    assert policy.fine.shape == (fine_cols, fine_rows, scene.max_tacks_fine + 1, 3)
    empty = tacksim.empty_policy(scene)
    assert not empty.coarse.any()
    empty.set_coarse(policy.coarse)
    empty.set_fine(policy.fine)
    empty.save(str(tmp_path / "copy.yaml"))
    assert (tmp_path / "copy.yaml").read_bytes() == (tmp_path / "cli.yaml").read_bytes()
    with pytest.raises(tacksim.InputError, match="expected shape"):
        empty.set_coarse(np.zeros((2, 2, 2, 3)))
    with pytest.raises(tacksim.InputError, match="finite"):
        empty.set_coarse(np.full(policy.coarse.shape, np.nan))


def test_a_moving_obstacle_table_has_the_feature_axis_and_round_trips(tmp_path):
    path = os.path.join(SOURCE, "scenes", "moving_obstacle.yaml")
    scene = tacksim.load_scene(path, ["policy.mode=moving", "policy.episodes=3000"])
    policy = tacksim.train(scene)
    cols, rows, fine_cols, fine_rows = scene.maze_shape
    assert policy.coarse.shape == (cols, rows, scene.max_tacks + 1, 130, 3)
    assert policy.fine.shape == (fine_cols, fine_rows, scene.max_tacks_fine + 1, 130, 3)
    assert policy.coarse[:, :, :, 1:, :].any(), "values learnt with the agent near"
    policy.save(str(tmp_path / "py.yaml"))
    tacksim_cli("train", path, "--set", "policy.mode=moving", "--set", "policy.episodes=3000",
                "--out", str(tmp_path / "cli.yaml"))
    assert (tmp_path / "py.yaml").read_bytes() == (tmp_path / "cli.yaml").read_bytes()
    empty = tacksim.empty_policy(scene)
    empty.set_coarse(policy.coarse)
    empty.set_fine(policy.fine)
    assert np.array_equal(empty.coarse, policy.coarse)
    with pytest.raises(tacksim.InputError, match="expected shape"):
        empty.set_coarse(np.zeros((cols, rows, scene.max_tacks + 1, 3)))
    # the greedy move reads the feature: some state's move changes with where the agent is
    assert any(policy.greedy(False, c, r, k, 0) != policy.greedy(False, c, r, k, o)
               for c in range(cols) for r in range(rows) for k in range(1, 4) for o in range(1, 130))
    with pytest.raises(tacksim.InputError, match="no such state"):
        policy.greedy(False, 3, 3, 1, 130)


def test_a_batch_from_python_has_the_rows_of_tacksim_batch(tmp_path):
    rows = tacksim.run_batch(TESTBED, seeds=4, first_seed=10, jobs=2)
    tacksim_cli("batch", TESTBED, "--seeds", "4", "--first-seed", "10", "--jobs", "1", "--out", str(tmp_path))
    with open(tmp_path / "runs.csv") as f:
        lines = f.read().splitlines()
    names = lines[0].split(",")
    csv = [dict(zip(names, line.split(","))) for line in lines[1:]]
    assert rows["seed"].tolist() == [10, 11, 12, 13]
    assert rows["outcome"].tolist() == [r["outcome"] for r in csv]
    assert rows["time_s"].tolist() == [float(r["time_s"]) for r in csv]
    dicts = tacksim.run_batch(TESTBED, seeds=2, first_seed=10, as_dicts=True)
    assert dicts[0]["seed"] == 10 and dicts[0]["outcome"] == csv[0]["outcome"]
    assert [tacksim.OUTCOMES[c] for c in rows["outcome_code"]] == rows["outcome"].tolist()


def test_wilson_interval():
    p, lo, hi = tacksim.wilson(5, 10)
    assert p == 0.5 and lo == pytest.approx(0.2366, abs=1e-4) and hi == pytest.approx(0.7634, abs=1e-4)
    assert tacksim.wilson(0, 0)[0] == 0.0
    with pytest.raises(tacksim.InputError):
        tacksim.wilson(3, 2)


def test_mcnemar_is_the_suites_exact_test():
    assert tacksim.mcnemar(0, 5) == pytest.approx(2 / 32, rel=1e-14)
    assert tacksim.mcnemar(4, 1) == pytest.approx(12 / 32, rel=1e-14)
    assert tacksim.mcnemar(0, 0) == 1.0
    with pytest.raises(tacksim.InputError):
        tacksim.mcnemar(-1, 2)


def test_policy_save_never_replaces_a_fifo_or_a_symlink(tmp_path):
    # issue 26: Policy.save went through the writer that replaced whatever stood at the path.
    policy = tacksim.train(tacksim.load_scene(TESTBED))
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(tacksim.InputError, match="is a FIFO"):
        policy.save(str(fifo))
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    (tmp_path / "real.yaml").write_text("keep")
    (tmp_path / "link.yaml").symlink_to(tmp_path / "real.yaml")
    with pytest.raises(tacksim.InputError, match="is a symbolic link"):
        policy.save(str(tmp_path / "link.yaml"))
    assert (tmp_path / "real.yaml").read_text() == "keep"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fifo", "link.yaml", "real.yaml"]


def test_a_star_index_sets_every_element_of_a_list(tmp_path):
    # wind.blowers[*].speed_mps was refused by overrides (fit --param took it).
    scene = tacksim.load_scene(TESTBED, {"wind.blowers[*].speed_mps": 3.0})
    one_by_one = tacksim.load_scene(TESTBED, {f"wind.blowers[{i}].speed_mps": 3.0 for i in range(8)})
    assert scene.sha256 == one_by_one.sha256 and scene.sha256 != tacksim.load_scene(TESTBED).sha256
    # and --set, as the command line takes it: the same scene as the eight keys one by one.
    sha = []
    for name, sets in (("star", ["wind.blowers[*].speed_mps=3"]), ("each", [f"wind.blowers[{i}].speed_mps=3" for i in range(8)])):
        tacksim_cli("hold", TESTBED, "--heading-deg", "45", "--duration-s", "1", *[x for k in sets for x in ("--set", k)],
                    "--out", str(tmp_path / name))
        sha.append(json.load(open(tmp_path / name / "summary.json"))["scene_sha256"])
    assert sha[0] == sha[1]
    with pytest.raises(tacksim.InputError, match=r"--set wind.blowers\[\*\].speed_mps=-1: wind.blowers\[0\].speed_mps: must be in"):
        tacksim.load_scene(TESTBED, {"wind.blowers[*].speed_mps": -1})
    with pytest.raises(tacksim.InputError, match=r"pool.width_m is not a list of the scene"):
        tacksim.load_scene(TESTBED, {"pool.width_m[*]": 1})
    with pytest.raises(tacksim.InputError, match=r"obstacles is empty"):
        tacksim.load_scene(os.path.join(os.path.dirname(TESTBED), "scenario1_open.yaml"), {"obstacles[*].radius_m": 1})
