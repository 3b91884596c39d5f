#!/usr/bin/python3
"""The paper's tabular Q-learning trained against the Bullet boat instead of the grid.

The maze-trained table (tacksim train: 500 episodes of the grid game, every move's outcome the
grid's) is compared, over the same evaluation seeds, with a table trained here by the same
Q-learning rule on the physics: tacksim.VecEnv in the maze action mode, where each move is sailed
by tacksim run's executor through the PID, and gusts, leeway, tacks that fail and the obstacle's
real footprint decide where the boat ends up. Rewards are the maze's, paid on the physical outcome.
The executor's look-ahead follows the table being learned (plan=): the agent's move first, then
the table's greedy moves as they are at that moment, which is how tacksim run sails a table.

The tables, and an untrained one (every Q zero: the greedy tie-break rule alone), are then sailed
closed-loop over the same seeds by tacksim batch's executor (run_batch), and once more one move at
a time without a plan (the look-ahead cut to the first move). Rates with Wilson 95% intervals;
docs/python.md reports what this finds.

    PYTHONPATH=build/python /usr/bin/python3 examples/q_learning_in_physics.py
"""

import argparse
import math
import os
import sys
import time

import numpy as np

import tacksim

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_SCENE = os.path.join(HERE, "..", "scenes", "testbed.yaml")


def allowed(counter, max_tacks):
    """The paper's rules (policy/qlearning.h Allowed): no up right after an up, only up after
    max_tacks tack steps."""
    if counter <= 0:
        return np.array([True, True, False])
    if counter >= max_tacks:
        return np.array([False, False, True])
    return np.array([True, True, True])


class Tables:
    """Q of the coarse maze and of the fine block, indexed [col, row, counter, action]."""

    def __init__(self, policy, scene):
        self.q = [policy.coarse, policy.fine]  # views: updates land in the C++ table the plan reads
        self.max_tacks = [scene.max_tacks, scene.max_tacks_fine]

    def state(self, obs):
        fine, col, row, counter = (int(v) for v in obs[8:12])
        return fine, col, row, counter

    def values(self, s):
        fine, col, row, counter = s
        return self.q[fine][col, row, counter]

    def mask(self, s):
        return allowed(s[3], self.max_tacks[s[0]])

    def best(self, s):
        v = np.where(self.mask(s), self.values(s), -np.inf)
        return float(v.max())


def train_in_physics(scene, episodes, num_envs, threads, seed, alpha, gamma, greedy):
    policy = tacksim.empty_policy(scene)
    tables = Tables(policy, scene)
    rng = np.random.default_rng(seed)
    vec = tacksim.VecEnv(scene, num_envs, threads=threads, action="maze", plan=policy)
    obs, _ = vec.reset(seed=seed)
    finished, decisions = 0, 0
    outcomes = {}
    chunk = []  # the outcomes of the present tenth of training
    reset_next = np.zeros(num_envs, dtype=bool)
    t0 = time.time()
    while finished < episodes:
        states = [tables.state(o) for o in obs]
        actions = np.empty(num_envs, dtype=np.int64)
        for i, s in enumerate(states):
            mask = tables.mask(s)
            if rng.random() < greedy:
                v = np.where(mask, tables.values(s), -np.inf)
                ties = np.flatnonzero(v == v.max())
                actions[i] = rng.choice(ties)
            else:
                actions[i] = rng.choice(np.flatnonzero(mask))
        next_obs, rewards, terminated, truncated, info = vec.step(actions)
        for i, s in enumerate(states):
            if reset_next[i]:  # this step began environment i's next episode: no transition
                continue
            decisions += 1
            s2 = tables.state(next_obs[i])
            target = rewards[i] + (0.0 if terminated[i] else gamma * tables.best(s2))
            q = tables.values(s)
            q[actions[i]] += alpha * (target - q[actions[i]])
            if terminated[i] or truncated[i]:
                finished += 1
                name = info["outcome"][i]
                outcomes[name] = outcomes.get(name, 0) + 1
                chunk.append(name)
                if finished % max(1, episodes // 10) == 0:
                    goal = sum(c in ("goal", "goal_adjacent") for c in chunk) / len(chunk)
                    print(f"  {finished}/{episodes} episodes, {decisions} moves, {time.time() - t0:.0f} s; "
                          f"goal or adjacent in the last {len(chunk)} (exploring): {goal:.2f}", file=sys.stderr)
                    chunk = []
        reset_next = terminated | truncated
        obs = next_obs
    return policy, outcomes, decisions, time.time() - t0


def sail_move_by_move(scene, policy, seeds, first_seed, threads):
    """Greedy moves of `policy` one at a time in the maze mode (no plan): each environment's first
    episode."""
    vec = tacksim.VecEnv(scene, seeds, threads=threads, action="maze")
    obs, _ = vec.reset(seed=first_seed)
    outcome = np.full(seeds, -1)
    while (outcome < 0).any():
        actions = np.array([policy.greedy(bool(o[8]), int(o[9]), int(o[10]), int(o[11])) for o in obs])
        obs, _, terminated, truncated, info = vec.step(actions)
        ended = (terminated | truncated) & (outcome < 0)
        outcome[ended] = info["outcome_code"][ended]
    return np.array([tacksim.OUTCOMES[c] for c in outcome])


def rates(outcomes):
    n = len(outcomes)
    out = {}
    for name, hit in (("goal", outcomes == "goal"),
                      ("goal or adjacent", (outcomes == "goal") | (outcomes == "goal_adjacent")),
                      ("collision", outcomes == "collision"), ("wall", outcomes == "wall"),
                      ("timeout", outcomes == "timeout")):
        out[name] = tacksim.wilson(int(hit.sum()), n)
    return out


def print_table(title, columns):
    names = list(next(iter(columns.values())).keys())
    print(f"\n{title}")
    header = "| rate | " + " | ".join(columns) + " |"
    print(header)
    print("|---" * (len(columns) + 1) + "|")
    for name in names:
        cells = [f"{p:.2f} [{lo:.2f}, {hi:.2f}]" for (p, lo, hi) in (columns[c][name] for c in columns)]
        print(f"| {name} | " + " | ".join(cells) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default=DEFAULT_SCENE, help="scene file (default: the testbed, scenario 3)")
    ap.add_argument("--episodes", type=int, default=4000, help="physics training episodes")
    ap.add_argument("--envs", type=int, default=32, help="environments stepped together while training")
    ap.add_argument("--threads", type=int, default=0, help="threads (0: one per core)")
    ap.add_argument("--seed", type=int, default=0, help="first training seed (exploration and gusts)")
    ap.add_argument("--alpha", type=float, default=0.2, help="learning rate (the grid's 1.0 assumes certain moves)")
    ap.add_argument("--gamma", type=float, default=0.9, help="discount per move, as in the grid")
    ap.add_argument("--greedy", type=float, default=0.9, help="probability of the greedy move while training")
    ap.add_argument("--eval-seeds", type=int, default=200, help="evaluation episodes per table and way")
    ap.add_argument("--first-eval-seed", type=int, default=100000, help="clear of the training seeds")
    ap.add_argument("--out", help="also write the physics-trained table here (tacksim run --policy reads it)")
    args = ap.parse_args()
    if args.first_eval_seed < args.seed + args.episodes + args.envs:
        ap.error("--first-eval-seed must lie past the training seeds")

    t_start = time.time()
    scene = tacksim.load_scene(args.scene)
    maze_table = tacksim.train(scene)
    print(f"maze-trained table: tacksim train, {scene.name}", file=sys.stderr)
    print(f"training in physics: {args.episodes} episodes on {args.envs} environments", file=sys.stderr)
    physics_table, outcomes, decisions, train_s = train_in_physics(
        scene, args.episodes, args.envs, args.threads, args.seed, args.alpha, args.gamma, args.greedy)
    print(f"trained in {train_s:.0f} s: {decisions} moves; training outcomes {dict(sorted(outcomes.items()))}")
    if args.out:
        physics_table.save(args.out)
        print(f"physics-trained table: {args.out}")

    n, first = args.eval_seeds, args.first_eval_seed
    # the untrained table (every Q zero) is the baseline: its greedy moves are the tie-break rule
    # alone (up when allowed, else the tack toward the goal's column).
    tables = (("maze-trained", maze_table), ("physics-trained", physics_table),
              ("untrained (Q = 0)", tacksim.empty_policy(scene)))
    batch = {name: rates(tacksim.run_batch(scene, n, first, args.threads, policy=table)["outcome"])
             for name, table in tables}
    print_table(f"tacksim batch's executor (look-ahead), {n} seeds from {first}:", batch)
    moves = {name: rates(sail_move_by_move(scene, table, n, first, args.threads)) for name, table in tables}
    print_table(f"one move at a time (the maze mode without a plan), the same {n} seeds:", moves)
    print(f"\n{time.time() - t_start:.0f} s in all")


if __name__ == "__main__":
    main()
