#!/usr/bin/python3
"""The speed of `import tacksim` (BENCHMARKS.md): one Env.step of 0.1 s from Python, the same 0.1 s
inside C++ (a one-environment VecEnv step, no Python objects per environment), and VecEnv's
environment-steps per second on 1 and 2 threads. This machine's speed drifts by tens of percent
within a minute, so the thread counts alternate finely: one VecEnv switches between 1 and 2
threads every 5 steps and each count's time is summed. Beside it, the same ratio of a plain C++
batch (run_batch, whole episodes per thread, no step-by-step synchronisation), alternating jobs
every 4 episodes: what the machine's two cores give at that moment, to read the vector's against.
Then the vector again beside a process that keeps one core busy: its waiting workers must not spin
(tacksim sets OMP_WAIT_POLICY=PASSIVE unless the environment says otherwise), so 2 threads stay
at least as fast as 1. And what a reset costs: plain, with reset(options={"overrides": ...}) (a
new set each time, or a recent one), against a fresh Env of the overridden scene.

    PYTHONPATH=build/python /usr/bin/python3 benchmarks/bench_python.py [--rounds 5]
"""

import argparse
import math
import os
import statistics
import subprocess
import sys
import time

import numpy as np

import tacksim

SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
TESTBED = os.path.join(SOURCE, "scenes", "testbed.yaml")
# long episodes for the per-step figures (no reset inside the timing); the vector benchmark keeps
# the scene as it is, walls and autoresets included.
OPEN_WATER = {"pool.walls": False, "episode.timeout_s": 36000}


def env_step_us(action, steps):
    env = tacksim.Env(TESTBED, action=action, overrides=OPEN_WATER)
    env.reset(seed=0)
    a = math.pi / 2 if action == "heading" else [0.1, 0.6]
    t0 = time.perf_counter()
    for _ in range(steps):
        env.step(a)
    return (time.perf_counter() - t0) / steps * 1e6


def core_step_us(steps):
    vec = tacksim.VecEnv(TESTBED, 1, threads=1, overrides=OPEN_WATER)
    vec.reset(seed=0)
    a = np.full((1, 1), math.pi / 2)
    t0 = time.perf_counter()
    for _ in range(steps):
        vec.step(a)
    return (time.perf_counter() - t0) / steps * 1e6


def vec_rates(num_envs, blocks, per_block=5):
    """(1-thread, 2-thread) env-steps/s of one VecEnv switching between them every few steps."""
    vec = tacksim.VecEnv(TESTBED, num_envs, threads=1, seed=0)
    vec.reset(seed=0)
    rng = np.random.default_rng(0)
    spent, steps = {1: 0.0, 2: 0.0}, {1: 0, 2: 0}
    for b in range(blocks):
        threads = 1 + b % 2
        vec.threads = threads
        actions = rng.uniform(0.0, math.pi, size=(per_block, num_envs, 1))
        t0 = time.perf_counter()
        for a in actions:
            vec.step(a)
        spent[threads] += time.perf_counter() - t0
        steps[threads] += per_block
    return tuple(num_envs * steps[t] / spent[t] for t in (1, 2))


def reset_us(resets):
    """Microseconds of: a fresh Env of the scene with overrides (what domain randomisation cost
    before reset options), reset(options=...) with a new blower speed every time, with one of a
    few recent sets, and a plain reset(seed=)."""
    speeds = 2.0 + np.arange(resets) * 1e-4  # a new value each time: never a recent set
    out = {}
    t0 = time.perf_counter()
    for v in speeds[:max(1, resets // 10)]:
        tacksim.Env(TESTBED, overrides={"wind.blowers[*].speed_mps": float(v)}).reset(seed=0)
    out["fresh Env with overrides"] = (time.perf_counter() - t0) / max(1, resets // 10) * 1e6
    env = tacksim.Env(TESTBED)
    env.reset(seed=0)
    for name, values in (("reset, new overrides", speeds), ("reset, a recent set", np.resize(speeds[:4], resets))):
        t0 = time.perf_counter()
        for v in values:
            env.reset(seed=0, options={"overrides": {"wind.blowers[*].speed_mps": float(v)}})
        out[name] = (time.perf_counter() - t0) / resets * 1e6
    t0 = time.perf_counter()
    for _ in range(resets):
        env.reset(seed=0)
    out["reset, no options"] = (time.perf_counter() - t0) / resets * 1e6
    return out


def busy_process():
    """A process that keeps one core busy (a plain Python loop): the competing load of a shared
    machine, beside which the vector's threads must not spin."""
    return subprocess.Popen([sys.executable, "-c", "while True: pass"])


def batch_ratio(scene, policy, blocks, per_block=4):
    """episodes/s on 2 jobs over 1 of run_batch, alternating every few episodes."""
    spent, runs = {1: 0.0, 2: 0.0}, {1: 0, 2: 0}
    for b in range(blocks):
        jobs = 1 + b % 2
        t0 = time.perf_counter()
        tacksim.run_batch(scene, per_block, first_seed=b // 2 * per_block, jobs=jobs, policy=policy)
        spent[jobs] += time.perf_counter() - t0
        runs[jobs] += per_block
    return (runs[2] / spent[2]) / (runs[1] / spent[1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--steps", type=int, default=3000, help="Env steps per round")
    ap.add_argument("--vec-steps", type=int, default=1000, help="VecEnv steps per round (half on each count)")
    ap.add_argument("--num-envs", type=int, default=64)
    ap.add_argument("--batch-seeds", type=int, default=160, help="episodes of the C++ batch reference per round")
    ap.add_argument("--resets", type=int, default=500, help="resets of each kind per round")
    args = ap.parse_args()
    scene = tacksim.load_scene(TESTBED)
    policy = tacksim.train(scene)
    rows = {"Env.step heading (0.1 s)": [], "Env.step rudder_sheet (0.1 s)": [], "C++ step (0.1 s)": [],
            "VecEnv 1 thread (env-steps/s)": [], "VecEnv 2 threads (env-steps/s)": [], "ratio 2/1": [],
            "C++ batch ratio 2/1 (reference)": [],
            "busy: VecEnv 1 thread (env-steps/s)": [], "busy: VecEnv 2 threads (env-steps/s)": [],
            "busy: ratio 2/1": []}
    for r in range(args.rounds):
        for name, us in reset_us(args.resets).items():
            rows.setdefault(name, []).append(us)
        rows["Env.step heading (0.1 s)"].append(env_step_us("heading", args.steps))
        rows["Env.step rudder_sheet (0.1 s)"].append(env_step_us("rudder_sheet", args.steps))
        rows["C++ step (0.1 s)"].append(core_step_us(args.steps))
        one, two = vec_rates(args.num_envs, max(2, args.vec_steps // 5))
        rows["VecEnv 1 thread (env-steps/s)"].append(one)
        rows["VecEnv 2 threads (env-steps/s)"].append(two)
        rows["ratio 2/1"].append(two / one)
        b = batch_ratio(scene, policy, max(2, args.batch_seeds // 4))
        rows["C++ batch ratio 2/1 (reference)"].append(b)
        # the same vector beside a process that keeps a core busy.
        busy = busy_process()
        try:
            time.sleep(0.2)
            bone, btwo = vec_rates(args.num_envs, max(2, args.vec_steps // 5))
        finally:
            busy.kill()
            busy.wait()
        rows["busy: VecEnv 1 thread (env-steps/s)"].append(bone)
        rows["busy: VecEnv 2 threads (env-steps/s)"].append(btwo)
        rows["busy: ratio 2/1"].append(btwo / bone)
        print(f"round {r + 1}/{args.rounds}: Env.step {rows['Env.step heading (0.1 s)'][-1]:.1f} us, "
              f"VecEnv {one:,.0f} -> {two:,.0f} env-steps/s ({two / one:.2f}x), batch {b:.2f}x, "
              f"beside a busy process {bone:,.0f} -> {btwo:,.0f} ({btwo / bone:.2f}x)", file=sys.stderr)
    print(f"| figure | median of {args.rounds} | min | max |")
    print("|---|---|---|---|")
    for name, v in rows.items():
        unit = " us" if "(0.1 s)" in name or "reset" in name or "fresh" in name else ("x" if "ratio" in name else "")
        fmt = (lambda x: f"{x:.1f}{unit}") if unit == " us" else ((lambda x: f"{x:.2f}x") if unit == "x" else (lambda x: f"{x:,.0f}"))
        print(f"| {name} | {fmt(statistics.median(v))} | {fmt(min(v))} | {fmt(max(v))} |")


if __name__ == "__main__":
    main()
