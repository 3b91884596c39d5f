"""tacksim.VecEnv: the same episodes as single environments, for any thread count, with autoreset."""

import math

import numpy as np
import pytest

import tacksim
from conftest import TESTBED

SHORT = {"episode.timeout_s": 3}  # episodes end often: autoreset is exercised


def test_vec_env_steps_the_same_episodes_as_single_envs():
    n = 4
    vec = tacksim.VecEnv(TESTBED, n, threads=2, overrides=SHORT)
    obs, info = vec.reset(seed=100)
    assert obs.shape == (n, len(tacksim.OBS_NAMES)) and obs.dtype == np.float32
    assert info["seed"].tolist() == [100, 101, 102, 103]
    envs = [tacksim.Env(TESTBED, overrides=SHORT) for _ in range(n)]
    singles = np.array([e.reset(seed=100 + i)[0] for i, e in enumerate(envs)])
    assert np.array_equal(obs, singles)
    rng = np.random.default_rng(0)
    pending = [False] * n
    episodes = [1] * n
    for _ in range(70):  # 7 s: every environment resets twice
        actions = rng.uniform(-math.pi, math.pi, size=(n, 1))
        obs, rew, term, trunc, info = vec.step(actions)
        for i, e in enumerate(envs):
            if pending[i]:  # next-step autoreset: the action is ignored, the new episode begins
                o, _ = e.reset(seed=100 + episodes[i] * n + i)
                episodes[i] += 1
                r, te, tr, t = 0.0, False, False, 0.0
                pending[i] = False
            else:
                o, r, te, tr, inf = e.step(actions[i])
                t = inf["t"]
                pending[i] = te or tr
                assert info["pose"][i].tolist() == inf["pose"].tolist()
            assert np.array_equal(obs[i], o) and rew[i] == r and term[i] == te and trunc[i] == tr
            assert info["t"][i] == t
    assert min(episodes) >= 3


@pytest.mark.parametrize("action", ["heading", "maze"])
def test_any_thread_count_gives_the_same_arrays(action):
    def run(threads):
        vec = tacksim.VecEnv(TESTBED, 8, threads=threads, action=action, overrides=SHORT)
        obs, _ = vec.reset(seed=3)
        out = [obs]
        rng = np.random.default_rng(1)
        for _ in range(40):
            a = rng.integers(0, 3, size=8) if action == "maze" else rng.uniform(0, 3, size=(8, 1))
            obs, rew, term, trunc, info = vec.step(a)
            out += [obs, rew[:, None], term[:, None], trunc[:, None], info["pose"], info["outcome"][:, None]]
        return out

    # 5 threads share 8 environments unevenly; 11 leave some threads without a share of their own.
    one, two, five, eleven = run(1), run(2), run(5), run(11)
    for a, b, c, d in zip(one, two, five, eleven):
        assert np.array_equal(a, b) and np.array_equal(a, c) and np.array_equal(a, d)


def test_the_threads_can_change_between_steps():
    vec = tacksim.VecEnv(TESTBED, 3, threads=1)
    assert vec.threads == 1
    vec.threads = 2
    assert vec.threads == 2
    with pytest.raises(tacksim.InputError):
        vec.threads = -1


def test_spaces_and_bad_actions():
    vec = tacksim.VecEnv(TESTBED, 5, action="maze")
    assert vec.action_space.shape == (5,) and vec.single_action_space.n == 3
    assert vec.observation_space.shape == (5, len(tacksim.OBS_NAMES))
    vec.reset(seed=0)
    vec.action_space.seed(0)
    vec.step(vec.action_space.sample())
    with pytest.raises(ValueError, match="expected 5 x 1"):
        vec.step(np.zeros(4))
    with pytest.raises(ValueError, match="maze action"):
        vec.step(np.array([0, 1, 2, 3, 0]))
    h = tacksim.VecEnv(TESTBED, 2)
    h.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        h.step(np.array([[0.0], [np.inf]]))
    with pytest.raises(tacksim.InputError):
        tacksim.VecEnv(TESTBED, 0)
    with pytest.raises(tacksim.InputError, match="callable"):
        tacksim.VecEnv(TESTBED, 2, reward=lambda o, i: 0.0)


def test_a_reset_without_a_seed_goes_on_with_each_environment_s_sequence():
    vec = tacksim.VecEnv(TESTBED, 3, seed=10, overrides=SHORT)
    obs, info = vec.reset()
    assert info["seed"].tolist() == [10, 11, 12]
    obs, info = vec.reset()
    assert info["seed"].tolist() == [13, 14, 15]
    assert np.array_equal(obs[1], tacksim.Env(TESTBED, overrides=SHORT).reset(seed=14)[0])
    for _ in range(31):  # 3.1 s: each environment's episode ends (3 s) and the next step resets it
        vec.step(np.zeros((3, 1)))
    assert vec.reset()[1]["seed"].tolist() == [19, 20, 21]
    assert vec.reset(seed=0)[1]["seed"].tolist() == [0, 1, 2]
