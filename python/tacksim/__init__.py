"""tacksim: the indoor testbed's Bullet sailboat as Gymnasium-style environments.

    import tacksim
    env = tacksim.Env("scenes/testbed.yaml", action="heading")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(0.785)

Env and VecEnv step the same C++ library as the tacksim command (no second implementation);
docs/python.md has the API reference, the observation's layout and the rewards.
"""

import math
import numbers
import os

import numpy as np

_HERE = os.path.dirname(os.path.abspath(__file__))
# an installed package (pip install ., cmake --install) carries its render module: found beside
# this file, unless the environment names another.
if os.path.exists(os.path.join(_HERE, "libtacksim_render.so")):
    os.environ.setdefault("TACKSIM_RENDER_MODULE", os.path.join(_HERE, "libtacksim_render.so"))
# VecEnv's OpenMP workers wait without spinning (spinning waits fight every other process on a
# busy machine: 50x slower). libgomp reads this once, when _core loads it just below;
# a value the user set stands.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from . import _core
from ._core import (MAX_ENVS, OBS_NAMES, OBSTACLE_FIELDS, OUTCOMES, InputError, Policy, Scene, empty_policy, load_policy, set_search_path,
                    mcnemar, train, wilson)

try:  # Gymnasium is optional: its spaces and base class when present, look-alikes otherwise.
    import gymnasium as _gym
    from gymnasium.spaces import Box, Dict, Discrete, MultiDiscrete
except ImportError:
    _gym = None
    from .spaces import Box, Dict, Discrete, MultiDiscrete

__version__ = _core.__version__

__all__ = ["__version__", "scenes_dir", "Env", "VecEnv", "Scene", "Policy", "InputError", "load_scene", "run_batch", "train", "empty_policy",
           "load_policy", "wilson", "mcnemar", "set_search_path", "OBS_NAMES", "OBS_INDEX", "OBSTACLE_FIELDS", "OUTCOMES",
           "MOVES", "Box", "Dict", "Discrete", "MultiDiscrete"]

OBS_INDEX = {name: i for i, name in enumerate(OBS_NAMES)}
MOVES = ("left", "right", "up")


def _yaml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        if not math.isfinite(v):
            raise InputError(f"override value {v!r}: not a finite number")
        return repr(float(v))
    if isinstance(v, (list, tuple, np.ndarray)):
        raise InputError(f"override value {v!r}: one number a key (a vector's elements as key[i])")
    return str(v)


def _override_texts(overrides):
    """`--set` texts from a dict {key: value} or a list of "key=value" strings."""
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{k}={_yaml_value(v)}" for k, v in overrides.items()]
    if isinstance(overrides, str):
        return [overrides]
    return [str(o) for o in overrides]


def scenes_dir():
    """The folder of the scene files that come with tacksim (testbed.yaml, the paper's scenarios,
    boats/): the installed package's own copy, or the source tree's beside a build."""
    packaged = os.path.join(_HERE, "scenes")
    if os.path.isdir(packaged):
        return packaged
    from ._paths import SCENES
    return SCENES


def load_scene(path, overrides=None):
    """Loads a scene file as `tacksim --set` would: `overrides` is a dict {"key.path": value} or
    a list of "key.path=value" strings, one scalar each (a vector's elements as "key[i]").
    Errors raise InputError (a ValueError) carrying the command's `file:line:col: key: what`
    text."""
    return _core.load_scene(os.fspath(path), _override_texts(overrides))


def _scene(scene, overrides):
    if isinstance(scene, Scene):
        return load_scene(scene.path, overrides) if overrides else scene
    return load_scene(scene, overrides)


def run_batch(scene, seeds, first_seed=0, jobs=0, policy=None, overrides=None, as_dicts=False):
    """The closed-loop episodes of seeds first_seed … first_seed+seeds−1 sailed by `policy` (a
    Policy, a table file, or None: the scene's policy trained now), as `tacksim batch` runs them,
    on `jobs` threads (0: one per core). Returns the runs.csv columns as numpy arrays (or, with
    as_dicts, one dict per run)."""
    s = _scene(scene, overrides)
    if isinstance(policy, (str, os.PathLike)):
        policy = load_policy(s, os.fspath(policy))
    cols = _core.run_batch(s, int(seeds), int(first_seed), int(jobs), policy)
    if not as_dicts:
        return cols
    keys = list(cols)
    return [{k: cols[k][i].item() for k in keys} for i in range(len(cols["seed"]))]


def _hz(decision_hz):
    return 0.0 if decision_hz is None else float(decision_hz)


def _reset_overrides(options):
    """The override texts of reset(options={"overrides": ...}), or None without the key."""
    if options is None:
        return None
    if not isinstance(options, dict):
        raise InputError(f"reset options {options!r}: expected a dict such as {{'overrides': {{...}}}}")
    unknown = sorted(set(options) - {"overrides"})
    if unknown:
        raise InputError(f"reset options {unknown}: the one option is 'overrides'")
    if "overrides" not in options:
        return None
    return _override_texts(options["overrides"])


def _vec_reset_overrides(options, num_envs):
    """One list of override texts per environment, or None: options["overrides"] is one set for
    all (a dict or a list of strings) or a list of num_envs sets (dicts, or None for the scene's own)."""
    if options is None or (isinstance(options, dict) and "overrides" not in options):
        _reset_overrides(options)  # the same checks of the options themselves
        return None
    _reset_overrides({k: None for k in options})
    o = options["overrides"]
    if isinstance(o, (list, tuple)) and o and all(x is None or isinstance(x, dict) for x in o):
        if len(o) != num_envs:
            raise InputError(f"reset options overrides: {len(o)} sets for {num_envs} environments")
        return [_override_texts(x) for x in o]
    texts = _override_texts(o)
    return [texts] * num_envs


_MAX_SEED = 1 << 53  # as the command line's --seed: every seed exact in a double and in JSON


def _exact_seed(seed, name="seed"):
    """`seed` as an int in [0, 2^53]; InputError for anything else (1.5, True, -1, 2^64 - 1)."""
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, numbers.Integral):
        raise InputError(f"{name} {seed!r}: expected an exact integer in [0, 2^53]")
    if not 0 <= int(seed) <= _MAX_SEED:
        raise InputError(f"{name} {int(seed)}: outside [0, 2^53]")
    return int(seed)


def _real_actions(action):
    """Refuses complex actions (numpy would drop the imaginary part with a warning)."""
    if np.iscomplexobj(action):
        raise InputError("action: complex numbers are not actions (real finite numbers)")
    return action


def _entropy_seed():
    return int(np.random.SeedSequence().entropy % _MAX_SEED)


def _reward_name(reward):
    if callable(reward):
        return "none"
    if reward not in ("maze", "progress"):
        raise InputError(f"reward {reward!r}: expected 'maze', 'progress' or a callable(obs, info)")
    return reward


def _action_space(scene, action, seed=None):
    if not isinstance(action, str):
        raise InputError(f"action {action!r}: expected maze, heading or rudder_sheet")
    if action == "maze":
        return Discrete(3, seed=seed)
    if action == "heading":
        return Box(-math.pi, math.pi, shape=(1,), dtype=np.float64, seed=seed)
    if action == "rudder_sheet":
        lim = scene.rudder_max
        return Box(np.array([-lim, 0.0]), np.array([lim, scene.sheet_max]), dtype=np.float64, seed=seed)
    raise InputError(f"action {action!r}: expected maze, heading or rudder_sheet")


def _observation_space(scene, observation, num_envs=None):
    lead = () if num_envs is None else (num_envs,)
    if not isinstance(observation, str) or observation not in ("vector", "dict"):
        raise InputError(f"observation {observation!r}: expected 'vector' or 'dict'")
    boat = Box(-np.inf, np.inf, shape=lead + (len(OBS_NAMES),), dtype=np.float32)
    if observation == "vector":
        return boat
    return Dict({"boat": boat,
                 "goal": Box(-np.inf, np.inf, shape=lead + (3,), dtype=np.float32),
                 "obstacles": Box(-np.inf, np.inf, shape=lead + (scene.obstacle_count, len(OBSTACLE_FIELDS)),
                                  dtype=np.float32)})


class _EnvLookAlike:
    """What gymnasium.Env gives an environment, when Gymnasium is not installed: `spec`,
    `np_random` (seeded by reset(seed=...), as Gymnasium seeds it), `unwrapped` and `with`."""

    spec = None
    _np_random = None

    @property
    def np_random(self):
        if self._np_random is None:
            self._np_random = np.random.default_rng()
        return self._np_random

    @np_random.setter
    def np_random(self, rng):
        self._np_random = rng

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self._np_random = np.random.default_rng(seed)

    @property
    def unwrapped(self):
        return self

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


_EnvBase = _gym.Env if _gym is not None else _EnvLookAlike


class Env(_EnvBase):
    """One boat in the pool, stepped by an agent (Gymnasium's Env API).

    scene: a scene file or Scene; action: "maze" (0 left, 1 right, 2 up at the maze's decision
    points, sailed by tacksim run's executor), "heading" (a heading for the PID, rad) or
    "rudder_sheet" (the two servo commands, rad); seed: the first episode's seed (later resets
    without a seed take the next ones); overrides: as load_scene; decision_hz: steps per second of
    sim time (default: the control rate; for "maze", one step per decision); reward: "maze",
    "progress" or a callable(obs, info) -> float; plan (maze mode): a Policy whose greedy moves the
    executor's look-ahead follows after the agent's move, as tacksim run sails a table (None: one
    move at a time); render_mode: None or "rgb_array".
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, scene, action="heading", seed=None, overrides=None, decision_hz=None, reward="maze",
                 plan=None, render_mode=None, render_size=(960, 720), camera="top", observation="vector"):
        if render_mode is not None and not (isinstance(render_mode, str) and render_mode == "rgb_array"):
            raise InputError(f"render_mode {render_mode!r}: expected None or 'rgb_array'")
        self.scene = _scene(scene, overrides)
        # what pickling makes the Env of again (the scene with its overrides, a picklable Scene).
        self._init = dict(scene=self.scene, action=action, seed=seed, decision_hz=decision_hz, reward=reward,
                          plan=plan, render_mode=render_mode, render_size=tuple(render_size), camera=camera,
                          observation=observation)
        self.action_mode = action
        self.observation_mode = observation
        self.action_space = _action_space(self.scene, action)
        self.observation_space = _observation_space(self.scene, observation)
        self._reward_fn = reward if callable(reward) else None
        self._core = _core.EnvCore(self.scene, action, _hz(decision_hz), _reward_name(reward), plan)
        self.decision_hz = self._core.decision_hz
        self.render_mode = render_mode
        self.render_size = tuple(render_size)
        self.camera = camera
        self._next_seed = None if seed is None else _exact_seed(seed)
        self._started = False
        self.metadata = dict(self.metadata, render_fps=self.decision_hz or self.scene.control_hz)

    def reset(self, *, seed=None, options=None):
        """A fresh episode: (observation, info). `seed` (an int) fixes all its randomness; without
        one, the seed after the last episode's (the constructor's first, or one from entropy).
        options={"overrides": {key: value}} sails this episode and the later ones on that
        version of the scene (the overrides after the constructor's; {} for the scene itself),
        made from the file as parsed once, without a new Env."""
        overrides = _reset_overrides(options)
        if seed is None and not self._started and self._next_seed is not None:
            seed = self._next_seed  # the constructor's seed seeds the first episode and np_random
        if seed is not None:
            self._next_seed = _exact_seed(seed)
        elif self._next_seed is None:
            self._next_seed = _entropy_seed()
        episode_seed = _exact_seed(self._next_seed)
        obs, info = self._core.reset(episode_seed, overrides)
        super().reset(seed=seed)  # np_random, as Gymnasium seeds it
        self._next_seed += 1
        self._started = True
        return self._observe(obs), info

    def _observe(self, obs):
        if self.observation_mode != "dict":
            return obs
        return {"boat": obs, "goal": self._core.goal, "obstacles": self._core.obstacles()}

    def step(self, action):
        """(observation, reward, terminated, truncated, info) after one decision."""
        if not self._started:
            raise RuntimeError("step() before reset()")
        obs, reward, terminated, truncated, info = self._core.step(_real_actions(action))
        obs = self._observe(obs)
        if self._reward_fn is not None:
            reward = float(self._reward_fn(obs, info))
        return obs, reward, terminated, truncated, info

    def get_state(self):
        """An exact snapshot of the episode: {"scene_sha256", "seed", "overrides", "actions",
        "t"}. The episode is deterministic, so set_state() makes it again bit for bit by sailing
        the seed with those overrides and actions (its cost is the episode's so far)."""
        if not self._started:
            raise RuntimeError("get_state() before reset()")
        return self._core.get_state()

    def set_state(self, state):
        """Makes the episode of get_state() again (an Env of the same scene); returns
        (observation, info) as they were then. In the maze mode with a plan, the plan's table is
        read as it is now: one edited since replays otherwise."""
        obs, info = self._core.set_state(dict(state))
        self._started = True
        return self._observe(obs), info

    def __getstate__(self):
        # the constructor's arguments, the seeds and the episode so far: unpickled, the Env is
        # made again and the episode sailed to where it was (bit for bit, as set_state).
        return {"init": self._init, "next_seed": self._next_seed, "started": self._started,
                "np_random": self._np_random, "episode": self._core.get_state() if self._started else None}

    def __setstate__(self, state):
        self.__init__(**state["init"])
        if state["episode"] is not None:
            self.set_state(state["episode"])
        self._next_seed = state["next_seed"]
        self._started = state["started"]
        self._np_random = state["np_random"]

    def render(self, hud=True):
        """The pool as an RGB array (height × width × 3, uint8), drawn off-screen, with the HUD
        (time, speed, headings, mode, the wind's key, a scale) unless hud=False; None unless
        render_mode is "rgb_array"."""
        if self.render_mode != "rgb_array":
            return None
        w, h = self.render_size
        return self._core.render(int(w), int(h), self.camera, bool(hud))

    def close(self):
        self._core.close()

    def __repr__(self):
        return f"tacksim.Env({self.scene.path!r}, action={self.action_mode!r})"


class VecEnv:
    """num_envs boats stepped together in C++ threads with the GIL released (Gymnasium's vector
    API, next-step autoreset): arrays in, arrays out. Environment i's k-th episode has seed
    seed + k·num_envs + i, whatever `threads` is (None: one per core)."""

    metadata = {"autoreset_mode": "NextStep", "render_modes": ["rgb_array"]}

    def __init__(self, scene, num_envs, threads=None, action="heading", seed=None, overrides=None,
                 decision_hz=None, reward="maze", plan=None, observation="vector", render_size=(960, 720),
                 camera="top"):
        if callable(reward):
            raise InputError("VecEnv reward: 'maze' or 'progress' (a callable would need Python per step)")
        if isinstance(num_envs, (bool, np.bool_)) or not isinstance(num_envs, numbers.Integral) \
                or not 1 <= int(num_envs) <= MAX_ENVS:
            raise InputError(f"num_envs {num_envs!r}: expected an integer in [1, {MAX_ENVS}]")
        self.scene = _scene(scene, overrides)
        self.num_envs = int(num_envs)
        self.action_mode = action
        self.single_action_space = _action_space(self.scene, action)
        self.observation_mode = observation
        self.single_observation_space = _observation_space(self.scene, observation)
        self.render_size = tuple(render_size)
        self.camera = camera
        if action == "maze":
            self.action_space = MultiDiscrete([3] * self.num_envs)
        else:
            a = self.single_action_space
            self.action_space = Box(np.broadcast_to(a.low, (self.num_envs,) + a.shape),
                                    np.broadcast_to(a.high, (self.num_envs,) + a.shape), dtype=np.float64)
        self.observation_space = _observation_space(self.scene, observation, self.num_envs)
        self._core = _core.VecEnvCore(self.scene, action, _hz(decision_hz), _reward_name(reward), self.num_envs,
                                      0 if threads is None else int(threads), plan)
        self.decision_hz = self._core.decision_hz
        self._seed = None if seed is None else _exact_seed(seed)
        self._started = False

    @property
    def threads(self):
        return self._core.threads

    @threads.setter
    def threads(self, n):
        self._core.threads = int(n)

    def reset(self, *, seed=None, options=None):
        """Resets all: (observations num_envs × 14, {"seed": each environment's episode seed}).
        With a seed s, environment i starts at s + i; with a list of num_envs seeds, at the i-th;
        without one, each environment goes on to the next episode of its sequence (the seed its
        autoreset would have taken); the first time without one, the constructor's seed or one
        from entropy. Environment i's later episodes (autoresets) have seeds s_i + k·num_envs.
        options={"overrides": {...}} sails every environment on that version of the scene from
        now on; a list of num_envs dicts (or None, the scene's own) gives each its own."""
        overrides = _vec_reset_overrides(options, self.num_envs)
        if seed is None and self._started:
            seeds = self._core.next_seeds()
        else:
            if seed is None:
                seed = self._seed if self._seed is not None else _entropy_seed()
            if isinstance(seed, (list, tuple, np.ndarray)):
                seeds = [_exact_seed(x) for x in seed]
                if len(seeds) != self.num_envs:
                    raise InputError(f"seed: {len(seeds)} seeds for {self.num_envs} environments")
            else:
                first = _exact_seed(seed)
                seeds = [_exact_seed(first + i, "seed + i") for i in range(self.num_envs)]
        obs = self._core.reset(list(seeds), overrides)
        self._started = True
        return self._observe(obs), {"seed": np.asarray(seeds, dtype=np.uint64)}

    def _observe(self, obs):
        if self.observation_mode != "dict":
            return obs
        return {"boat": obs, "goal": self._core.goals(), "obstacles": self._core.obstacles()}

    def step(self, actions):
        """actions: num_envs moves (maze) or num_envs × action_size numbers. Returns observations,
        rewards, terminated, truncated (arrays) and info: t, pose (num_envs × 6), outcome (codes
        into tacksim.OUTCOMES), clearance."""
        if not self._started:
            raise RuntimeError("step() before reset()")
        obs, reward, terminated, truncated, info = self._core.step(_real_actions(actions))
        return self._observe(obs), reward, terminated, truncated, info

    def render(self, indices=None, hud=True):
        """The pools of environments `indices` (None: all) as RGB arrays stacked len × height ×
        width × 3 (uint8), drawn off-screen one after the other as Env.render draws one."""
        if not self._started:
            raise RuntimeError("render() before reset()")
        if indices is None:
            indices = range(self.num_envs)
        elif isinstance(indices, numbers.Integral):
            indices = [indices]
        w, h = self.render_size
        frames = [self._core.render(int(i), int(w), int(h), self.camera, bool(hud)) for i in indices]
        if not frames:
            return np.zeros((0, int(h), int(w), 3), dtype=np.uint8)
        return np.stack(frames)

    def close(self):
        self._core.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __repr__(self):
        return f"tacksim.VecEnv({self.scene.path!r}, num_envs={self.num_envs}, action={self.action_mode!r})"


def _register():
    from gymnasium.envs.registration import register, registry
    scene = os.path.join(scenes_dir(), "testbed.yaml")
    for env_id, action in (("tacksim/Testbed-v0", "heading"), ("tacksim/TestbedMaze-v0", "maze")):
        if env_id not in registry:
            register(id=env_id, entry_point="tacksim:Env", kwargs={"scene": scene, "action": action})


if _gym is not None:
    _register()
