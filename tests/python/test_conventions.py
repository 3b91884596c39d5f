"""Gymnasium's conventions: reset options, seed lists, pickling, exact snapshots, the dict
observation and VecEnv.render, each held to the fresh-environment result it stands for."""

import copy
import math
import os
import pickle
import shutil

import numpy as np
import pytest

import tacksim
from conftest import TESTBED

WIND3 = {"wind.blowers[*].speed_mps": 3.0}
SHORT = {"episode.timeout_s": 3}


def sail(env, heading, steps=None):
    """Steps a heading until the episode ends (or `steps` steps); returns every step's results."""
    out = []
    while steps is None or len(out) < steps:
        obs, r, te, tr, info = env.step(heading)
        out.append((obs, r, te, tr, info))
        if te or tr:
            break
    return out


def same(a, b):
    """Two step results equal to the bit (observations, reward, flags, info arrays)."""
    (oa, ra, tea, tra, ia), (ob, rb, teb, trb, ib) = a, b
    assert np.array_equal(oa, ob) and ra == rb and tea == teb and tra == trb
    assert ia["t"] == ib["t"] and ia["outcome"] == ib["outcome"] and np.array_equal(ia["pose"], ib["pose"])


def test_reset_overrides_sail_as_a_fresh_env_of_that_scene_bit_for_bit():
    env = tacksim.Env(TESTBED)
    env.reset(seed=0)
    sail(env, 0.3, steps=20)  # an episode of the scene itself first
    obs, info = env.reset(seed=0, options={"overrides": WIND3})
    fresh = tacksim.Env(TESTBED, overrides=WIND3)
    obs2, info2 = fresh.reset(seed=0)
    assert np.array_equal(obs, obs2)
    a, b = sail(env, math.pi / 4), sail(fresh, math.pi / 4)
    assert len(a) == len(b) and len(a) > 50
    for x, y in zip(a, b):
        same(x, y)
    # the wind changed the run: the overrides were applied, not ignored.
    plain = tacksim.Env(TESTBED)
    plain.reset(seed=0)
    c = sail(plain, math.pi / 4)
    assert not np.array_equal(a[-1][4]["pose"], c[-1][4]["pose"])


def test_overrides_stand_until_a_reset_gives_others_and_an_empty_set_is_the_scene_itself():
    env = tacksim.Env(TESTBED)
    env.reset(seed=3, options={"overrides": {"wind.blowers[*].speed_mps": 2.5}})
    env.reset(seed=3)
    kept = sail(env, 0.5, steps=30)
    ref = tacksim.Env(TESTBED, overrides={"wind.blowers[*].speed_mps": 2.5})
    ref.reset(seed=3)
    for x, y in zip(kept, sail(ref, 0.5, steps=30)):
        same(x, y)
    env.reset(seed=3, options={"overrides": {}})
    back = sail(env, 0.5, steps=30)
    plain = tacksim.Env(TESTBED)
    plain.reset(seed=3)
    for x, y in zip(back, sail(plain, 0.5, steps=30)):
        same(x, y)
    # options without "overrides" keep the version too; a list of key=value texts is taken.
    env.reset(seed=3, options={"overrides": ["wind.blowers[*].speed_mps=2.5"]})
    env.reset(seed=3, options={})
    for x, y in zip(sail(env, 0.5, steps=30), kept):
        same(x, y)


def test_a_refused_override_leaves_the_episode_as_it_was():
    env = tacksim.Env(TESTBED)
    env.reset(seed=1)
    sail(env, 0.4, steps=10)
    ref = tacksim.Env(TESTBED)
    ref.reset(seed=1)
    sail(ref, 0.4, steps=10)
    with pytest.raises(tacksim.InputError, match="wind.blowers.0..speed_mps"):
        env.reset(seed=5, options={"overrides": {"wind.blowers[*].speed_mps": -3.0}})
    with pytest.raises(tacksim.InputError, match="no_such_key"):
        env.reset(seed=5, options={"overrides": {"no_such_key": 1}})
    with pytest.raises(tacksim.InputError, match="the one option is 'overrides'"):
        env.reset(seed=5, options={"override": WIND3})
    for x, y in zip(sail(env, 0.4, steps=10), sail(ref, 0.4, steps=10)):
        same(x, y)


def test_vec_env_takes_a_list_of_seeds_and_overrides_for_each_environment():
    n = 3
    seeds = [10, 200, 3000]
    sets = [dict(SHORT, **WIND3), None, dict(SHORT, **{"goal.radius_m": 0.3})]
    vec = tacksim.VecEnv(TESTBED, n, threads=2)
    obs, info = vec.reset(seed=seeds, options={"overrides": sets})
    assert info["seed"].tolist() == seeds
    envs = [tacksim.Env(TESTBED, overrides=s) for s in sets]
    assert np.array_equal(obs, np.array([e.reset(seed=s)[0] for e, s in zip(envs, seeds)]))
    pending, episodes, resets = [False] * n, [1] * n, 0
    for _ in range(60):  # 6 s: the short episodes reset, the long one does not
        obs, rew, term, trunc, vinfo = vec.step(np.full((n, 1), 0.6))
        for i, e in enumerate(envs):
            if pending[i]:  # next-step autoreset keeps the environment's version and its seed sequence
                o, _ = e.reset(seed=seeds[i] + episodes[i] * n)
                episodes[i] += 1
                resets += 1
                pending[i] = False
                assert np.array_equal(obs[i], o)
            else:
                o, r, te, tr, inf = e.step(0.6)
                assert np.array_equal(obs[i], o) and rew[i] == r and vinfo["t"][i] == inf["t"]
                pending[i] = te or tr
    assert resets >= 2 and episodes[1] == 1
    # a reset without a seed goes on with each sequence; one set for all applies to all.
    obs, info = vec.reset(options={"overrides": WIND3})
    assert info["seed"].tolist() == [seeds[i] + episodes[i] * n for i in range(n)]
    e = tacksim.Env(TESTBED, overrides=WIND3)
    assert np.array_equal(obs[1], e.reset(seed=int(info["seed"][1]))[0])
    with pytest.raises(tacksim.InputError, match="2 seeds for 3 environments"):
        vec.reset(seed=[1, 2])
    with pytest.raises(tacksim.InputError, match="2 sets for 3 environments"):
        vec.reset(seed=0, options={"overrides": [{}, {}]})
    with pytest.raises(tacksim.InputError, match=r"outside \[0, 2\^53\]"):
        vec.reset(seed=[0, 1, 2**53 + 1])


@pytest.mark.parametrize("copier", ["pickle", "deepcopy"])
def test_an_env_pickled_at_10_s_ends_where_one_never_pickled_ends(copier):
    env = tacksim.Env(TESTBED, seed=7, overrides={"pool.walls": False, "episode.timeout_s": 30})
    env.reset(options={"overrides": WIND3})
    head = sail(env, math.pi / 4, steps=100)
    assert head[-1][4]["t"] == pytest.approx(10.0)
    twin = pickle.loads(pickle.dumps(env)) if copier == "pickle" else copy.deepcopy(env)
    assert twin.np_random.bit_generator.state == env.np_random.bit_generator.state
    a, b = sail(env, math.pi / 4), sail(twin, math.pi / 4)
    assert len(a) == len(b) == 200 and a[-1][4]["outcome"] == "timeout"
    for x, y in zip(a, b):
        same(x, y)
    # the next episode of each takes the same seed
    assert env.reset()[1]["seed"] == twin.reset()[1]["seed"] == 8


def test_a_maze_env_with_a_plan_pickles_mid_episode():
    scene = tacksim.load_scene(TESTBED)
    plan = tacksim.train(scene)
    greedy = lambda o: plan.greedy(bool(o[8]), int(o[9]), int(o[10]), int(o[11]))  # noqa: E731

    def moves(env, obs, n=None):
        out = []
        while n is None or len(out) < n:
            out.append(env.step(greedy(obs)))
            obs = out[-1][0]
            if out[-1][2] or out[-1][3]:
                break
        return out

    env = tacksim.Env(scene, action="maze", plan=plan)
    obs, _ = env.reset(seed=2)
    head = moves(env, obs, 4)
    twin = pickle.loads(pickle.dumps(env))
    a, b = moves(env, head[-1][0]), moves(twin, head[-1][0])
    assert len(a) == len(b) > 3
    for x, y in zip(a, b):
        same(x, y)


def test_get_state_and_set_state_make_the_episode_again_exactly():
    env = tacksim.Env(TESTBED, action="rudder_sheet")
    env.reset(seed=11)
    rng = np.random.default_rng(0)
    for _ in range(50):
        env.step([rng.uniform(-0.3, 0.3), rng.uniform(0, 1.0)])
    state = env.get_state()
    assert state["actions"].shape == (50, 2) and state["seed"] == 11 and state["t"] == pytest.approx(5.0)
    actions = [[rng.uniform(-0.3, 0.3), rng.uniform(0, 1.0)] for _ in range(30)]
    later = [env.step(a) for a in actions]
    obs, info = env.set_state(state)
    assert info["t"] == state["t"]
    for a, x in zip(actions, later):
        same(env.step(a), x)
    # another Env of the scene takes the state; an Env of another scene refuses it.
    other = tacksim.Env(TESTBED, action="rudder_sheet")
    other.set_state(state)
    same(other.step(actions[0]), later[0])
    with pytest.raises(tacksim.InputError, match="another scene"):
        tacksim.Env(TESTBED, action="rudder_sheet", overrides={"goal.radius_m": 0.3}).set_state(state)
    with pytest.raises(tacksim.InputError, match="actions must be steps x 2"):
        env.set_state(dict(state, actions=np.zeros((3, 1))))
    with pytest.raises(RuntimeError, match="before reset"):
        tacksim.Env(TESTBED).get_state()


def test_a_scene_pickles_as_its_file_and_an_edited_file_is_refused(tmp_path):
    shutil.copytree(os.path.dirname(TESTBED), tmp_path / "scenes")
    path = str(tmp_path / "scenes" / "testbed.yaml")
    scene = tacksim.load_scene(path, {"goal.radius_m": 0.3})
    back = pickle.loads(pickle.dumps(scene))
    assert back.sha256 == scene.sha256 and back.overrides == scene.overrides and back.goal[2] == 0.3
    with open(path) as f:
        text = f.read()
    assert "timeout_s: 120" in text
    with open(path, "w") as f:
        f.write(text.replace("timeout_s: 120", "timeout_s: 61"))
    blob = pickle.dumps(scene)
    with pytest.raises(tacksim.InputError, match="not the one pickled"):
        pickle.loads(blob)


def test_a_policy_pickles_with_every_q_value_exact():
    scene = tacksim.load_scene(TESTBED)
    policy = tacksim.train(scene)
    policy.coarse[1, 1, 0, 2] = 0.1 + 0.2  # a value with no short decimal form
    back = copy.deepcopy(policy)
    assert np.array_equal(back.coarse, policy.coarse) and np.array_equal(back.fine, policy.fine)
    assert back.scene.sha256 == scene.sha256
    back.coarse[0, 0, 0, 0] = 5.0  # a copy, not a view of the same table
    assert policy.coarse[0, 0, 0, 0] != 5.0
    policy.coarse[0, 0, 0, 0] = np.inf
    with pytest.raises(tacksim.InputError, match="not finite"):
        pickle.dumps(policy)


def test_the_dict_observation_carries_the_goal_and_the_obstacles():
    env = tacksim.Env(TESTBED, observation="dict")
    vector = tacksim.Env(TESTBED)
    obs, _ = env.reset(seed=4)
    assert np.array_equal(obs["boat"], vector.reset(seed=4)[0])
    assert obs in env.observation_space
    scene = tacksim.load_scene(TESTBED)
    o = __import__("json").loads(scene.to_json())["obstacles"][0]
    assert obs["goal"].tolist() == pytest.approx(list(scene.goal))
    row = dict(zip(tacksim.OBSTACLE_FIELDS, obs["obstacles"][0]))
    assert (row["x"], row["y"]) == pytest.approx(tuple(o["center_m"]))
    assert (row["size_x"], row["size_y"], row["vx"], row["vy"]) == pytest.approx((*o["size_m"], 0.0, 0.0))
    for _ in range(30):
        obs, *_ = env.step(0.8)
    # the distance from the sensed position to the box's edge (the box is not turned).
    x, y = obs["boat"][0], obs["boat"][1]
    dx = max(abs(x - row["x"]) - row["size_x"] / 2, 0.0)
    dy = max(abs(y - row["y"]) - row["size_y"] / 2, 0.0)
    assert obs["obstacles"][0][8] == pytest.approx(math.hypot(dx, dy), abs=1e-5)
    # the goal is the episode's version's
    obs, _ = env.reset(seed=4, options={"overrides": {"goal.position_m[0]": 3.5}})
    assert obs["goal"][0] == 3.5
    vec = tacksim.VecEnv(TESTBED, 2, observation="dict")
    vobs, _ = vec.reset(seed=4, options={"overrides": [{"goal.radius_m": 0.3}, None]})
    assert vobs["boat"].shape == (2, 14) and vobs["obstacles"].shape == (2, 1, len(tacksim.OBSTACLE_FIELDS))
    assert vobs["goal"][:, 2].tolist() == pytest.approx([0.3, 0.2])
    assert vobs in vec.observation_space
    vobs, *_ = vec.step(np.zeros((2, 1)))
    assert vobs in vec.observation_space


def test_vec_env_renders_the_environments_it_is_asked_for():
    vec = tacksim.VecEnv(TESTBED, 3, render_size=(320, 240))
    vec.reset(seed=[0, 1, 2])
    for _ in range(5):
        vec.step(np.full((3, 1), 0.7))
    frames = vec.render([2, 0])
    assert frames.shape == (2, 240, 320, 3) and frames.dtype == np.uint8
    env = tacksim.Env(TESTBED, render_mode="rgb_array", render_size=(320, 240))
    env.reset(seed=2)
    for _ in range(5):
        env.step(0.7)
    assert np.array_equal(frames[0], env.render())
    assert not np.array_equal(frames[0], frames[1])
    assert vec.render().shape[0] == 3 and vec.render(1, hud=False).shape == (1, 240, 320, 3)
    with pytest.raises(tacksim.InputError, match="no environment 3 of 3"):
        vec.render([3])


def test_the_dict_observation_shows_a_moving_obstacle_where_motion_capture_saw_it():
    path = os.path.join(os.path.dirname(TESTBED), "moving_obstacle.yaml")
    env = tacksim.Env(path, observation="dict", overrides={"sensors.mocap.noise_m": 0.0})
    obs, _ = env.reset(seed=0)
    rows = [obs["obstacles"][0]]
    for _ in range(30):
        obs, *_ = env.step(0.8)
        rows.append(obs["obstacles"][0])
    field = {n: i for i, n in enumerate(tacksim.OBSTACLE_FIELDS)}
    # it leaves (4, 5) toward (6.5, 5) at 0.25 m/s: the capture's sample lags the step by its latency.
    for k, row in enumerate(rows[1:], start=1):
        t = 0.1 * k
        stamp = math.floor((t - 0.02) * 120 + 1e-9) / 120  # the last 120 Hz sample delivered by t
        assert row[field["x"]] == pytest.approx(4.0 + 0.25 * stamp, abs=1e-5)
        assert row[field["y"]] == pytest.approx(5.0) and row[field["vy"]] == 0.0
        assert row[field["vx"]] == pytest.approx(0.25)
        x, y = obs["boat"][0], obs["boat"][1]
    assert rows[-1][field["distance"]] == pytest.approx(math.hypot(x - rows[-1][0], y - rows[-1][1]) - 0.2, abs=1e-5)
