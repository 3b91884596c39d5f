"""tacksim.Env: Gymnasium's API, the command's physics bit for bit, determinism, rewards, errors."""

import math
import os
import resource

import numpy as np
import pytest

import tacksim
from conftest import TESTBED, last_row, tacksim_cli


def run_to_end(env, action, limit_s=math.inf):
    while True:
        obs, reward, terminated, truncated, info = env.step(action)
        if terminated or truncated or info["t"] >= limit_s - 1e-9:
            return obs, reward, terminated, truncated, info


def test_heading_env_ends_where_tacksim_hold_ends_bit_for_bit(tmp_path):
    env = tacksim.Env(TESTBED, action="heading")
    env.reset(seed=0)
    _, _, _, _, info = run_to_end(env, math.pi / 4, limit_s=60.0)
    tacksim_cli("hold", TESTBED, "--heading-deg", "45", "--duration-s", "60", "--seed", "0", "--out", str(tmp_path))
    row = last_row(tmp_path / "trajectory.csv")
    assert info["t"] == float(row["t"]) and info["outcome"] == "wall"
    want = [float(row[k]) for k in ("x", "y", "z", "roll", "pitch", "yaw")]
    assert info["pose"].tolist() == want  # exact: the same library, the same steps


def sail_table(env, policy, seed):
    obs, info = env.reset(seed=seed)
    moves = 0
    while True:
        fine, col, row, counter = (int(v) for v in obs[8:12])
        obs, reward, terminated, truncated, info = env.step(policy.greedy(bool(fine), col, row, counter))
        moves += 1
        if terminated or truncated:
            return info, moves


@pytest.mark.parametrize("lookahead,plan", [(3, True), (1, False)])
def test_maze_env_sails_as_tacksim_run_sails_its_table(tmp_path, lookahead, plan):
    # the table's greedy moves, given by the agent at each decision, sail tacksim run's run to the
    # bit: with the table as the plan the look-ahead follows it as tacksim run's does; without a
    # plan the executor goes one move at a time, which is tacksim run with one move of look-ahead.
    scene = tacksim.load_scene(TESTBED, {"control.lookahead_moves": lookahead})
    policy = tacksim.train(scene)
    table = tmp_path / "q.yaml"
    policy.save(str(table))
    env = tacksim.Env(scene, action="maze", plan=policy if plan else None)
    info, moves = sail_table(env, policy, 3)
    tacksim_cli("run", TESTBED, "--policy", str(table), "--seed", "3", "--set", f"control.lookahead_moves={lookahead}",
                "--out", str(tmp_path / "run"))
    row = last_row(tmp_path / "run" / "trajectory.csv")
    assert info["pose"].tolist() == [float(row[k]) for k in ("x", "y", "z", "roll", "pitch", "yaw")]
    assert info["outcome"] == tacksim_json(tmp_path / "run" / "summary.json")["outcome"]
    assert moves > 5


def test_the_plan_is_the_table_as_it_is_now():
    # the executor reads the plan at every control tick: writing the table's view changes the run.
    scene = tacksim.load_scene(TESTBED)
    policy = tacksim.train(scene)
    env = tacksim.Env(scene, action="maze", plan=policy)
    before, _ = sail_table(env, policy, 5)
    again, _ = sail_table(env, policy, 5)
    assert again["pose"].tolist() == before["pose"].tolist()
    policy.coarse[:] = 0.0  # in place: the plan becomes the tie-break rule
    after, _ = sail_table(env, policy, 5)
    assert after["pose"].tolist() != before["pose"].tolist()
    with pytest.raises(tacksim.InputError, match="only the maze action mode"):
        tacksim.Env(scene, action="heading", plan=policy)
    other = tacksim.train(tacksim.load_scene(TESTBED, {"obstacles[0].center_m[0]": 3.0}))
    with pytest.raises(tacksim.InputError, match="another maze"):
        tacksim.Env(scene, action="maze", plan=other)


def tacksim_json(path):
    import json
    with open(path) as f:
        return json.load(f)


@pytest.mark.parametrize("action", ["heading", "maze", "rudder_sheet"])
def test_api_follows_gymnasium(action):
    env = tacksim.Env(TESTBED, action=action, seed=1)
    obs, info = env.reset()
    assert isinstance(obs, np.ndarray) and obs.dtype == np.float32 and obs.shape == (len(tacksim.OBS_NAMES),)
    assert env.observation_space.contains(obs)
    assert isinstance(info, dict) and info["t"] == 0.0 and info["seed"] == 1
    env.action_space.seed(0)
    for _ in range(5):
        a = env.action_space.sample()
        assert env.action_space.contains(a)
        obs, reward, terminated, truncated, info = env.step(a)
        assert obs.dtype == np.float32 and env.observation_space.contains(obs)
        assert isinstance(reward, float) and isinstance(terminated, bool) and isinstance(truncated, bool)
        assert info["pose"].shape == (6,) and info["outcome"] in tacksim.OUTCOMES
        if terminated or truncated:
            break
    if action == "maze":
        assert info["action_mask"].dtype == np.int8 and info["action_mask"].shape == (3,)
    assert env.unwrapped is env
    env.close()


def test_steps_last_one_decision_period_and_the_rate_must_divide_physics():
    env = tacksim.Env(TESTBED, action="heading", decision_hz=2)
    assert env.decision_hz == 2.0
    env.reset(seed=0)
    _, _, _, _, info = env.step(math.pi / 2)
    assert info["t"] == 0.5
    assert tacksim.Env(TESTBED).decision_hz == 10.0  # the scene's control rate
    assert tacksim.Env(TESTBED, action="maze").decision_hz is None  # to the next decision
    with pytest.raises(tacksim.InputError, match="decision_hz: must divide physics.rate_hz \\(240\\)"):
        tacksim.Env(TESTBED, decision_hz=7)


def test_maze_steps_end_at_a_new_maze_state():
    env = tacksim.Env(TESTBED, action="maze")
    obs, _ = env.reset(seed=2)
    for _ in range(12):
        before = tuple(obs[8:12])
        obs, _, terminated, truncated, info = env.step(2 if obs[11] > 0 else 0)
        if terminated or truncated:
            break
        assert tuple(obs[8:12]) != before
        assert info["action_mask"].tolist() in ([1, 1, 0], [1, 1, 1], [0, 0, 1])


def test_same_seed_same_observations_and_other_seeds_differ():
    def trace(seed):
        env = tacksim.Env(TESTBED, action="heading")
        rng = np.random.default_rng(7)
        obs, _ = env.reset(seed=seed)
        out = [obs]
        for _ in range(60):
            obs, _, terminated, truncated, _ = env.step(rng.uniform(0.5, 2.5))
            out.append(obs)
            if terminated or truncated:
                break
        return np.array(out)

    a, b, c = trace(11), trace(11), trace(12)
    assert np.array_equal(a, b)
    assert a.shape != c.shape or not np.array_equal(a, c)


def test_resets_without_a_seed_take_the_next_seeds():
    env = tacksim.Env(TESTBED, seed=5)
    assert [env.reset()[1]["seed"] for _ in range(3)] == [5, 6, 7]
    assert env.reset(seed=40)[1]["seed"] == 40 and env.reset()[1]["seed"] == 41
    assert tacksim.Env(TESTBED).reset(seed=9)[0].tolist() == tacksim.Env(TESTBED).reset(seed=9)[0].tolist()


def test_rudder_sheet_mode_turns_the_boat_the_rudders_way():
    # positive rudder puts the trailing edge to port and turns the bow to port (CCW, yaw grows).
    turned = {}
    for rudder in (-0.4, 0.0, 0.4):
        env = tacksim.Env(TESTBED, action="rudder_sheet")
        obs, _ = env.reset(seed=0)
        for _ in range(30):
            obs, _, terminated, _, info = env.step([rudder, 0.6])
            assert not terminated
        turned[rudder] = math.remainder(info["pose"][5] - math.pi / 4, math.tau)
        assert obs[tacksim.OBS_INDEX["rudder"]] == pytest.approx(rudder, abs=1e-6)  # the servo got there
    assert turned[0.4] > 0.2 and turned[-0.4] < -0.2 and abs(turned[0.0]) < 0.2


def test_the_sensed_pose_is_the_true_pose_plus_capture_noise_and_delay():
    env = tacksim.Env(TESTBED, action="heading")
    env.reset(seed=0)
    for _ in range(50):
        obs, _, _, _, info = env.step(math.pi / 4)
    i = tacksim.OBS_INDEX
    # 20 ms latency at ≈0.5 m/s, 2 mm noise: within a few centimetres, but not equal.
    assert abs(obs[i["x"]] - info["pose"][0]) < 0.05 and obs[i["x"]] != np.float32(info["pose"][0])
    speed = math.hypot(obs[i["vx"]], obs[i["vy"]])
    assert 0.1 < speed < 1.5
    assert math.cos(math.atan2(obs[i["vy"]], obs[i["vx"]]) - math.pi / 4) > 0.9  # moving the way it points


def test_rewards_maze_progress_and_callable():
    env = tacksim.Env(TESTBED, action="heading")
    env.reset(seed=0)
    rewards = []
    while True:
        _, r, terminated, truncated, info = env.step(math.pi / 4)
        rewards.append(r)
        if terminated or truncated:
            break
    assert info["outcome"] == "wall" and rewards[-1] == -1.0 and set(rewards[:-1]) == {0.0}

    env = tacksim.Env(TESTBED, action="heading", reward="progress")
    env.reset(seed=0)
    goal = np.array([4.0, 9.5])
    d0 = np.linalg.norm(np.array([1.8, 0.8]) - goal)
    total = 0.0
    while True:
        _, r, terminated, truncated, info = env.step(math.pi / 4)
        total += r
        if terminated or truncated:
            break
    assert total == pytest.approx(d0 - np.linalg.norm(info["pose"][:2] - goal) - 1.0, abs=1e-9)

    env = tacksim.Env(TESTBED, reward=lambda obs, info: info["t"])
    env.reset(seed=0)
    assert env.step(0.0)[1] == pytest.approx(0.1)
    with pytest.raises(tacksim.InputError):
        tacksim.Env(TESTBED, reward="distance")


def test_misuse_raises():
    env = tacksim.Env(TESTBED, action="maze")
    with pytest.raises(RuntimeError):
        env.step(0)  # before reset
    env.reset(seed=0)
    with pytest.raises(ValueError, match="maze action"):
        env.step(3)
    with pytest.raises(ValueError, match="expected 1 number"):
        env.step([0, 1])
    h = tacksim.Env(TESTBED)
    h.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        h.step(float("nan"))
    run_to_end(h, math.pi / 4)
    with pytest.raises(RuntimeError, match="call reset"):
        h.step(0.0)
    with pytest.raises(tacksim.InputError, match="expected maze, heading or rudder_sheet"):
        tacksim.Env(TESTBED, action="tiller")
    with pytest.raises(tacksim.InputError, match="the one option is .overrides."):
        h.reset(options={"start": 1})


@pytest.mark.parametrize("hz", [1e-9, 1e-300, 0.05, 241.0, -1.0, math.inf])
def test_a_decision_rate_outside_the_scenes_bounds_is_refused(hz):
    # 1e-9 Hz made 2.4e11 physics steps a decision, cast to int: the interpreter crashed at step().
    with pytest.raises(tacksim.InputError, match=r"decision_hz .*must be in \[0.1, physics.rate_hz 240\]"):
        tacksim.Env(TESTBED, decision_hz=hz)
    with pytest.raises(tacksim.InputError, match="decision_hz"):
        tacksim.VecEnv(TESTBED, 2, decision_hz=hz)
    assert tacksim.Env(TESTBED, decision_hz=0.1).decision_hz == 0.1  # the bounds themselves are rates


def test_render_draws_the_pool_off_screen():
    env = tacksim.Env(TESTBED, render_mode="rgb_array", render_size=(320, 240))
    env.reset(seed=0)
    for _ in range(10):
        env.step(math.pi / 4)
    img = env.render()
    assert img.shape == (240, 320, 3) and img.dtype == np.uint8
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 20  # water, walls, boat, arrows, HUD
    # the water is blue: more blue than red over the picture
    assert img[..., 2].mean() > img[..., 0].mean()
    assert tacksim.Env(TESTBED).render() is None
    env.close()  # frees the drawing; a later render makes another
    assert np.array_equal(env.render(), img)
    # without the HUD: another picture of the same shape, the same each time, and back again.
    bare = env.render(hud=False)
    assert bare.shape == img.shape and not np.array_equal(bare, img)
    assert np.array_equal(env.render(hud=False), bare) and np.array_equal(env.render(), img)


def rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * (os.sysconf("SC_PAGE_SIZE") // 1024)


def test_many_resets_do_not_leak():
    env = tacksim.Env(TESTBED, action="maze")
    for seed in range(300):
        env.reset(seed=seed)
        env.step(0)
    before = rss_kib()
    for seed in range(3000):
        env.reset(seed=seed)
        env.step(0)
    grown = rss_kib() - before
    assert grown < 4096, f"RSS grew {grown} KiB over 3000 resets"
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss > 0


def test_gymnasium_env_checker_passes():
    gym = pytest.importorskip("gymnasium")
    from gymnasium.utils.env_checker import check_env
    for action in ("heading", "maze", "rudder_sheet"):
        check_env(tacksim.Env(TESTBED, action=action), skip_render_check=True)
    assert gym.make("tacksim/Testbed-v0") is not None


def test_a_timeout_is_truncated_and_a_wall_is_terminated():
    # Gymnasium's split: the clock running out is truncation, an outcome of the boat's own (the
    # wall here) is termination; never both.
    env = tacksim.Env(TESTBED, action="heading", overrides={"episode.timeout_s": 2.0})
    env.reset(seed=0)
    _, _, terminated, truncated, info = run_to_end(env, math.pi / 2)
    assert info["outcome"] == "timeout" and truncated and not terminated
    env = tacksim.Env(TESTBED, action="heading")
    env.reset(seed=0)
    _, _, terminated, truncated, info = run_to_end(env, math.pi / 4)
    assert info["outcome"] == "wall" and terminated and not truncated
    vec = tacksim.VecEnv(TESTBED, 2, action="heading", overrides={"episode.timeout_s": 2.0})
    vec.reset(seed=0)
    for _ in range(100):
        _, _, terminated, truncated, info = vec.step(np.full(2, math.pi / 2))
        if truncated.any() or terminated.any():
            break
    assert truncated.all() and not terminated.any()


def test_spec_np_random_and_with_as_gymnasium_has_them():
    with tacksim.Env(TESTBED) as env:
        assert env.spec is None and env.unwrapped is env
        env.reset(seed=11)
        a = env.np_random.random(3)
        env.reset(seed=11)
        assert np.array_equal(env.np_random.random(3), a)  # seeded by reset, as Gymnasium seeds it
        assert np.array_equal(a, np.random.default_rng(11).random(3))
    with tacksim.VecEnv(TESTBED, 2) as vec:
        vec.reset(seed=0)
