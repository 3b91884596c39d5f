"""What Gymnasium's check_env checks, as the project's own tests (Gymnasium is not packaged by
Debian, so its checker cannot run here): one test per check, named as docs/python.md's table
names it, over every action mode and both observations."""

import copy
import inspect
import math

import numpy as np
import pytest

import tacksim
from conftest import TESTBED

KINDS = [("heading", "vector"), ("maze", "vector"), ("rudder_sheet", "vector"), ("heading", "dict")]


def make(kind, **kw):
    action, observation = kind
    return tacksim.Env(TESTBED, action=action, observation=observation, **kw)


def equivalent(a, b):
    """Exact equality of observations, rewards and infos (nested dicts, arrays, scalars)."""
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(equivalent(a[k], b[k]) for k in a)
    if isinstance(a, np.ndarray):
        return isinstance(b, np.ndarray) and a.shape == b.shape and a.dtype == b.dtype and bool(np.all(a == b))
    return type(a) is type(b) and a == b


def spaces_of(space):
    return list(space.spaces.values()) if isinstance(space, tacksim.Dict) else [space]


@pytest.mark.parametrize("kind", KINDS)
def test_spaces_are_spaces_with_consistent_bounds(kind):
    env = make(kind)
    for space in spaces_of(env.observation_space) + [env.action_space]:
        assert hasattr(space, "sample") and hasattr(space, "contains") and hasattr(space, "seed")
        if isinstance(space, tacksim.Box):
            assert space.low.shape == space.high.shape == space.shape
            assert space.low.dtype == space.high.dtype == space.dtype
            assert bool(np.all(space.low <= space.high)) and not bool(np.any(space.low == space.high))
    assert all(s.dtype == np.float32 for s in spaces_of(env.observation_space))


@pytest.mark.parametrize("kind", KINDS)
def test_reset_has_keyword_seed_and_options_and_no_seed_method(kind):
    env = make(kind)
    params = inspect.signature(env.reset).parameters
    assert params["seed"].kind is inspect.Parameter.KEYWORD_ONLY and params["seed"].default is None
    assert params["options"].kind is inspect.Parameter.KEYWORD_ONLY and params["options"].default is None
    assert "return_info" not in params
    assert not callable(getattr(env, "seed", None))  # the old seed() API is not offered
    env.reset(options={})  # options accepted, empty


@pytest.mark.parametrize("kind", KINDS)
def test_reset_returns_an_observation_in_the_space_and_an_info_dict(kind):
    env = make(kind)
    result = env.reset()
    assert isinstance(result, tuple) and len(result) == 2
    obs, info = result
    assert obs in env.observation_space and isinstance(info, dict)


@pytest.mark.parametrize("kind", KINDS)
def test_a_seeded_reset_is_deterministic_and_seeds_np_random_as_gymnasium_does(kind):
    env = make(kind)
    obs1, _ = env.reset(seed=123)
    rng1 = copy.deepcopy(env.np_random)
    assert rng1.bit_generator.state == np.random.default_rng(123).bit_generator.state
    obs2, _ = env.reset()
    assert env.np_random.bit_generator.state == rng1.bit_generator.state  # not reseeded without a seed
    obs3, _ = env.reset(seed=123)
    obs4, _ = env.reset()
    assert equivalent(obs1, obs3) and equivalent(obs2, obs4)
    assert all(o in env.observation_space for o in (obs1, obs2, obs3, obs4))
    env.reset(seed=456)
    assert env.np_random.bit_generator.state != rng1.bit_generator.state


@pytest.mark.parametrize("kind", KINDS)
def test_step_returns_five_values_of_the_right_types(kind):
    env = make(kind)
    env.reset(seed=0)
    env.action_space.seed(0)
    for _ in range(20):
        result = env.step(env.action_space.sample())
        assert isinstance(result, tuple) and len(result) == 5
        obs, reward, terminated, truncated, info = result
        assert obs in env.observation_space
        assert isinstance(reward, (float, np.floating)) and math.isfinite(reward)
        assert isinstance(terminated, bool) and isinstance(truncated, bool)
        assert isinstance(info, dict)
        if terminated or truncated:
            break


@pytest.mark.parametrize("kind", KINDS)
def test_a_step_is_deterministic_for_the_same_seed_and_action(kind):
    env = make(kind)
    env.action_space.seed(123)
    action = env.action_space.sample()
    env.reset(seed=123)
    first = env.step(action)
    rng = copy.deepcopy(env.np_random)
    env.reset(seed=123)
    second = env.step(action)
    assert env.np_random.bit_generator.state == rng.bit_generator.state
    for a, b in zip(first, second):
        assert equivalent(a, b)
    assert first[3] is False  # no truncation after one step


def test_render_modes_are_declared_and_rgb_array_gives_an_image():
    env = tacksim.Env(TESTBED, render_mode="rgb_array", render_size=(320, 240))
    assert isinstance(env.metadata["render_modes"], list) and env.render_mode in env.metadata["render_modes"]
    assert isinstance(env.metadata["render_fps"], (int, float)) and env.metadata["render_fps"] > 0
    env.reset(seed=0)
    frame = env.render()
    assert isinstance(frame, np.ndarray) and frame.dtype == np.uint8 and frame.shape == (240, 320, 3)
    assert tacksim.Env(TESTBED).render() is None  # render_mode None draws nothing
    with pytest.raises(tacksim.InputError, match="render_mode"):
        tacksim.Env(TESTBED, render_mode="human")


def test_close_may_be_called_twice():
    env = tacksim.Env(TESTBED, render_mode="rgb_array", render_size=(160, 120))
    env.reset(seed=0)
    env.render()
    env.close()
    env.close()
    with tacksim.Env(TESTBED) as e:  # the context manager closes too
        e.reset(seed=0)


def test_the_environment_is_unwrapped_and_has_a_spec_attribute():
    env = tacksim.Env(TESTBED)
    assert env.unwrapped is env
    assert hasattr(env, "spec")
