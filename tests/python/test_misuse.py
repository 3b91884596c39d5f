"""Issue 29's bad-input campaign, each reproducer a test: what crashed the interpreter or was
taken silently is now an InputError (a ValueError) naming the value."""

import math
import os

import numpy as np
import pytest

import tacksim
from tacksim import _core
from conftest import SOURCE, TESTBED

SCENARIO2 = os.path.join(SOURCE, "scenes", "scenario2_coarse.yaml")
SCENARIO3 = os.path.join(SOURCE, "scenes", "scenario3_c2f.yaml")


@pytest.mark.parametrize("seed", [2**53 + 1, 2**64 - 1, -1, 1.5, True, "3", np.float64(2.0)])
def test_seeds_are_exact_integers_in_0_to_2_to_53(seed):
    env = tacksim.Env(TESTBED)
    with pytest.raises(tacksim.InputError, match="seed"):
        env.reset(seed=seed)
    with pytest.raises(tacksim.InputError, match="seed"):
        tacksim.Env(TESTBED, seed=seed)
    vec = tacksim.VecEnv(TESTBED, 2)
    with pytest.raises(tacksim.InputError, match="seed"):
        vec.reset(seed=seed)
    with pytest.raises(tacksim.InputError, match="seed"):
        tacksim.VecEnv(TESTBED, 2, seed=seed)


def test_the_largest_seed_and_numpy_integers_are_taken():
    env = tacksim.Env(TESTBED)
    _, info = env.reset(seed=np.int64(2**53))
    assert info["seed"] == 2**53
    vec = tacksim.VecEnv(TESTBED, 2)
    assert vec.reset(seed=np.uint32(7))[1]["seed"].tolist() == [7, 8]


def test_complex_actions_are_refused():
    env = tacksim.Env(TESTBED, action="rudder_sheet")
    env.reset(seed=0)
    with pytest.raises(tacksim.InputError, match="complex"):
        env.step(np.array([0.1 + 1j, 0.5]))
    vec = tacksim.VecEnv(TESTBED, 2)
    vec.reset(seed=0)
    with pytest.raises(tacksim.InputError, match="complex"):
        vec.step(np.full((2, 1), 0.5 + 0.5j))


def test_a_nul_in_a_path_is_refused_not_cut(tmp_path):
    with pytest.raises(tacksim.InputError, match="scene: a NUL byte in the path"):
        tacksim.load_scene(TESTBED + "\0.extra")
    scene = tacksim.load_scene(TESTBED)
    with pytest.raises(tacksim.InputError, match="policy: a NUL byte"):
        tacksim.load_policy(scene, str(tmp_path / "q.yaml") + "\0x")
    with pytest.raises(tacksim.InputError, match="save: a NUL byte"):
        tacksim.train(scene).save(str(tmp_path / "q.yaml") + "\0x")
    with pytest.raises(tacksim.InputError, match="search path: a NUL byte"):
        tacksim.set_search_path([str(tmp_path) + "\0"])
    assert not list(tmp_path.iterdir())


def test_a_table_made_infinite_through_its_view_is_refused_where_it_is_used(tmp_path):
    scene = tacksim.load_scene(TESTBED)
    policy = tacksim.train(scene)
    policy.coarse[2, 0, 0, 2] = math.inf  # the view writes the table's memory directly
    with pytest.raises(tacksim.InputError, match="save: the table holds a Q value that is not finite"):
        policy.save(str(tmp_path / "q.yaml"))
    with pytest.raises(tacksim.InputError, match="policy: the table holds"):
        tacksim.run_batch(scene, 2, policy=policy)
    with pytest.raises(tacksim.InputError, match="plan: the table holds"):
        tacksim.Env(scene, action="maze", plan=policy)
    assert not (tmp_path / "q.yaml").exists()


def test_run_batch_refuses_a_table_of_another_maze():
    # the command line and Env(plan=...) refused it; run_batch sailed scenario 2's table on 3's maze.
    table2 = tacksim.train(tacksim.load_scene(SCENARIO2))
    with pytest.raises(tacksim.InputError, match="policy: the table is of another maze than this scene's"):
        tacksim.run_batch(SCENARIO3, 2, policy=table2)


def test_the_cores_refuse_none_for_a_scene():
    with pytest.raises(tacksim.InputError, match="scene: None"):
        _core.EnvCore(None, "heading", 0.0, "maze")
    with pytest.raises(tacksim.InputError, match="scene: None"):
        _core.VecEnvCore(None, "heading", 0.0, "maze", 2, 1)


def test_random_arguments_raise_python_errors_never_crash():
    # a randomised harness of the module's argument parsing: every call either works or raises
    # one of Python's errors; a crash would end this process (and fail the test run).
    rng = np.random.default_rng(29)
    values = [None, True, -1, 0, 1, 3, 2**31, 2**63, 2**64, -2**63, 1e-300, 1e300, math.nan, math.inf, -math.inf,
              1.5, 1j, "", "heading", "maze", "rudder_sheet", "x\0y", b"bytes", [], [1, 2], [[1.0]],
              np.zeros(0), np.zeros((2, 2)), np.full((64, 2), np.nan), {"a": 1}, object(), TESTBED]
    pick = lambda: values[rng.integers(len(values))]  # noqa: E731
    env = tacksim.Env(TESTBED, overrides={"pool.walls": False})
    vec = tacksim.VecEnv(TESTBED, 3, threads=1)
    calls = [
        lambda: tacksim.Env(TESTBED, action=pick(), decision_hz=pick()),
        lambda: tacksim.Env(pick(), action="heading"),
        lambda: tacksim.Env(TESTBED, reward=pick(), render_mode=pick()),
        lambda: tacksim.VecEnv(TESTBED, pick(), threads=pick()),
        lambda: tacksim.VecEnv(TESTBED, 2, action=pick(), decision_hz=pick()),
        lambda: env.reset(seed=pick()),
        lambda: env.step(pick()),
        lambda: vec.reset(seed=pick()),
        lambda: vec.step(pick()),
        lambda: setattr(vec, "threads", pick()),
        lambda: tacksim.load_scene(pick(), pick()),
        lambda: tacksim.load_scene(TESTBED, {"wind.blowers[0].speed_mps": pick()}),
        lambda: tacksim.wilson(pick(), pick()),
        lambda: tacksim.run_batch(TESTBED, pick(), jobs=1),
        lambda: env.reset(seed=0, options={"overrides": {"wind.blowers[*].speed_mps": pick()}}),
        lambda: env.reset(options={pick(): pick()} if isinstance(pick(), str) else pick()),
        lambda: env.reset(seed=0, options={"overrides": pick()}),
        lambda: vec.reset(seed=[pick(), pick(), pick()]),
        lambda: vec.reset(seed=0, options={"overrides": [pick(), pick(), pick()]}),
        lambda: env.set_state(pick()),
        lambda: env.set_state(dict(env.get_state(), actions=pick())),
        lambda: env.set_state(dict(env.get_state(), seed=pick())),
        lambda: env.set_state(dict(env.get_state(), overrides=pick())),
        lambda: tacksim.Env(TESTBED, observation=pick()),
        lambda: vec.render(pick()),
    ]
    env.reset(seed=0)
    vec.reset(seed=0)
    for _ in range(400):
        try:
            calls[rng.integers(len(calls))]()
        except (TypeError, ValueError, RuntimeError, OverflowError):
            pass


@pytest.mark.parametrize("n", [0, -1, 2**31, tacksim.MAX_ENVS + 1, 1.5, True])
def test_a_vector_of_more_environments_than_a_machine_holds_is_refused_before_anything_is_made(n):
    # 2^31 environments made Python ask for 16 GiB of action bounds before C++ refused the count.
    with pytest.raises(tacksim.InputError, match=r"num_envs .*\[1, 16384\]"):
        tacksim.VecEnv(TESTBED, n)
