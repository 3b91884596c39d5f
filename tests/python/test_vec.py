"""tacksim.VecEnv: the same episodes as single environments, for any thread count, with autoreset."""

import math
import os
import threading
import time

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
            out += [obs, rew[:, None], term[:, None], trunc[:, None], info["pose"], info["outcome_code"][:, None]]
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


@pytest.mark.parametrize("threads", [10**6, 1025, -1])
def test_a_thread_count_outside_0_to_1024_is_refused(threads):
    # VecEnv.threads = 10**6 then step() ended the interpreter (OpenMP could not make them).
    vec = tacksim.VecEnv(TESTBED, 2)
    with pytest.raises(tacksim.InputError, match=r"threads .*must be in \[0, 1024\]"):
        vec.threads = threads
    with pytest.raises(tacksim.InputError, match="threads"):
        tacksim.VecEnv(TESTBED, 2, threads=threads)
    vec.reset(seed=0)
    vec.step(np.zeros((2, 1)))  # still usable


def hammer(target, calls):
    """`calls` from two threads at once; the errors they met (the process must survive)."""
    errors, barrier = [], threading.Barrier(2)

    def worker():
        barrier.wait()
        for _ in range(calls):
            try:
                target()
            except RuntimeError as e:
                errors.append(str(e))

    threads = [threading.Thread(target=worker) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return errors


@pytest.mark.parametrize("run", range(3))
def test_two_threads_on_one_environment_get_an_error_not_a_crash(run):
    # stepping one Env or VecEnv from two threads crashed the interpreter ("double free"), and so
    # did a reset in one thread while another stepped.
    env = tacksim.Env(TESTBED, overrides={"pool.walls": False, "episode.timeout_s": 3600})
    env.reset(seed=run)
    errors = hammer(lambda: env.step(0.5), 300)
    assert all("in use by another thread" in e for e in errors)
    env.step(0.5)  # usable afterwards
    vec = tacksim.VecEnv(TESTBED, 8, threads=2, overrides={"pool.walls": False, "episode.timeout_s": 3600})
    vec.reset(seed=run)
    calls = iter(range(10**9))
    errors = hammer(lambda: vec.step(np.full((8, 1), 0.5)) if next(calls) % 2 else vec.reset(seed=1), 200)
    assert errors and all("in use by another thread" in e for e in errors)
    vec.step(np.full((8, 1), 0.5))


def test_a_forked_child_steps_its_vector_on_one_thread():
    # after a VecEnv had stepped on OpenMP's threads, a forked child's next step hung.
    vec = tacksim.VecEnv(TESTBED, 8, threads=2)
    vec.reset(seed=0)
    before = vec.step(np.full((8, 1), 0.5))[0]
    expected = tacksim.VecEnv(TESTBED, 8, threads=1)
    expected.reset(seed=0)
    expected.step(np.full((8, 1), 0.5))
    want = expected.step(np.full((8, 1), 0.7))[0]
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: one more step, its observations to the parent
        try:
            os.write(w, vec.step(np.full((8, 1), 0.7))[0].tobytes())
        finally:
            os._exit(0)
    os.close(w)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and os.waitpid(pid, os.WNOHANG) == (0, 0):
        time.sleep(0.05)
    if time.monotonic() >= deadline:
        os.kill(pid, 9)
        os.waitpid(pid, 0)
        pytest.fail("the forked child's step hung")
    got = np.frombuffer(os.read(r, 1 << 20), dtype=np.float32).reshape(want.shape)
    os.close(r)
    assert np.array_equal(got, want) and before.shape == want.shape


def test_outcomes_are_names_everywhere_with_their_codes_beside():
    # Env's info["outcome"] was a name and VecEnv's a code: both are names now, as run_batch's.
    vec = tacksim.VecEnv(TESTBED, 3, threads=1)
    vec.reset(seed=0)
    env = tacksim.Env(TESTBED)
    env.reset(seed=0)
    *_, info = vec.step(np.full((3, 1), 0.5))
    *_, one = env.step(0.5)
    assert info["outcome"].tolist() == ["running"] * 3 and one["outcome"] == "running"
    assert [tacksim.OUTCOMES[c] for c in info["outcome_code"]] == info["outcome"].tolist()
    assert tacksim.OUTCOMES[one["outcome_code"]] == one["outcome"]
