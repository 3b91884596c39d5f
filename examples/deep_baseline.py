#!/usr/bin/python3
"""A deep baseline (the paper's outlook): a DQN that chooses the paper's moves from the boat's
observation, trained against the Bullet boat, then sailed over the benchmark suite's seeds.

Each scene's network is trained on tacksim.VecEnv in the maze action mode with the dict
observation: the boat's 14 numbers, the goal, and every obstacle's place, velocity and distance
(so a moving obstacle is seen moving). Its move is sailed by tacksim run's executor, whose
look-ahead continues with the untrained table's greedy moves (plan=empty_policy) — the executor
alone of `tacksim suite` with the network choosing every move instead of the tie-break rule, so the
two are compared seed by seed. Double DQN with a target network, a replay buffer, ε-greedy
exploration decaying to 0.05, the paper's discount (0.9 a move) and its maze rewards paid on the
physical outcome; moves the paper's rules forbid are masked. Training uses seeds from 1,000,000
(clear of the suite's 0–999).

    PYTHONPATH=build/python /usr/bin/python3 examples/deep_baseline.py --out out/deep

writes OUT/suite.csv (the rows of `tacksim suite`'s suite.csv for policy "dqn", with the paired
counts against the executor alone) and prints the table; `tacksim plot suite out/suite/suite.csv
out/deep/suite.csv --out F.png` draws both. Needs Debian's python3-torch.
"""

import argparse
import csv
import glob
import os
import sys
import time

import numpy as np
import torch

import tacksim

HERE = os.path.dirname(os.path.abspath(__file__))
SUITE = os.path.join(HERE, "..", "scenes", "suite")
TRAIN_SEEDS = 1_000_000


def allowed(counter, max_tacks):
    """The paper's rules (policy/qlearning.h Allowed) for each environment: no up right after an
    up, only up after max_tacks tack steps."""
    m = np.ones((len(counter), 3), dtype=bool)
    m[counter <= 0, 2] = False
    m[counter >= max_tacks, :2] = False
    return m


def features(obs):
    """The network's input from the dict observation: the boat's state in pool units, the goal and
    each obstacle relative to the sensed position."""
    b = obs["boat"]
    x, y, yaw = b[:, 0], b[:, 1], b[:, 2]
    w, l = 8.0, 10.0
    f = [x / w, y / l, np.cos(yaw), np.sin(yaw), b[:, 3], b[:, 4], b[:, 5], np.cos(b[:, 6]), np.sin(b[:, 6]),
         b[:, 7] / 3.0, b[:, 8], b[:, 11] / 4.0]
    g = obs["goal"]
    f += [(g[:, 0] - x) / w, (g[:, 1] - y) / l]
    o = obs["obstacles"]  # num_envs × obstacles × OBSTACLE_FIELDS
    for k in range(o.shape[1]):
        f += [(o[:, k, 0] - x) / w, (o[:, k, 1] - y) / l, o[:, k, 2], o[:, k, 3], np.minimum(o[:, k, 8], 3.0) / 3.0]
    return np.stack(f, axis=1).astype(np.float32)


class Net(torch.nn.Module):
    def __init__(self, n_in):
        super().__init__()
        self.f = torch.nn.Sequential(torch.nn.Linear(n_in, 128), torch.nn.ReLU(), torch.nn.Linear(128, 128),
                                     torch.nn.ReLU(), torch.nn.Linear(128, 3))

    def forward(self, x):
        return self.f(x)


def masked_greedy(net, feats, mask):
    with torch.no_grad():
        q = net(torch.from_numpy(feats)).numpy()
    return np.where(mask, q, -np.inf).argmax(axis=1)


def max_tacks_of(obs, scene):
    fine = obs["boat"][:, 8] > 0.5
    return np.where(fine, scene.max_tacks_fine, scene.max_tacks)


def train(scene, steps, envs, threads, seed, log):
    """Double DQN over `steps` moves (summed over the environments)."""
    rng = np.random.default_rng(seed)
    torch.manual_seed(seed)
    vec = tacksim.VecEnv(scene, envs, threads=threads, action="maze", observation="dict",
                         plan=tacksim.empty_policy(scene))
    obs, _ = vec.reset(seed=TRAIN_SEEDS + seed)
    feats = features(obs)
    net, target = Net(feats.shape[1]), Net(feats.shape[1])
    target.load_state_dict(net.state_dict())
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    cap = 100_000
    buf_s = np.zeros((cap, feats.shape[1]), np.float32)
    buf_s2, buf_a = np.zeros_like(buf_s), np.zeros(cap, np.int64)
    buf_r, buf_done, buf_m2 = np.zeros(cap, np.float32), np.zeros(cap, np.float32), np.zeros((cap, 3), bool)
    n, done_moves, episodes, goals, next_log, t0 = 0, 0, 0, [], 200, time.time()
    fresh = np.zeros(envs, dtype=bool)  # this step starts the environment's next episode
    while done_moves < steps:
        eps = max(0.05, 1.0 - done_moves / (0.6 * steps))
        mask = allowed(obs["boat"][:, 11], max_tacks_of(obs, scene))
        act = masked_greedy(net, feats, mask)
        explore = rng.random(envs) < eps
        for i in np.flatnonzero(explore):
            act[i] = rng.choice(np.flatnonzero(mask[i]))
        obs2, rew, term, trunc, info = vec.step(act)
        feats2 = features(obs2)
        mask2 = allowed(obs2["boat"][:, 11], max_tacks_of(obs2, scene))
        for i in np.flatnonzero(~fresh):
            k = n % cap
            buf_s[k], buf_s2[k], buf_a[k], buf_r[k] = feats[i], feats2[i], act[i], rew[i]
            buf_done[k], buf_m2[k] = float(term[i]), mask2[i]
            n += 1
            done_moves += 1
            if term[i] or trunc[i]:
                episodes += 1
                goals.append(info["outcome"][i] == "goal")
        fresh = term | trunc
        obs, feats = obs2, feats2
        if n >= 1000:  # a gradient step per vector step, once the buffer has some moves
            for _ in range(2):
                j = rng.integers(0, min(n, cap), 256)
                s, s2 = torch.from_numpy(buf_s[j]), torch.from_numpy(buf_s2[j])
                with torch.no_grad():
                    a2 = torch.where(torch.from_numpy(buf_m2[j]), net(s2), torch.tensor(-1e9)).argmax(1, keepdim=True)
                    y = torch.from_numpy(buf_r[j]) + 0.9 * (1 - torch.from_numpy(buf_done[j])) * \
                        target(s2).gather(1, a2).squeeze(1)
                q = net(s).gather(1, torch.from_numpy(buf_a[j]).unsqueeze(1)).squeeze(1)
                loss = torch.nn.functional.smooth_l1_loss(q, y)
                opt.zero_grad()
                loss.backward()
                opt.step()
            with torch.no_grad():  # Polyak averaging of the target
                for p, tp in zip(net.parameters(), target.parameters()):
                    tp.mul_(0.99).add_(0.01 * p)
        if log and episodes >= next_log:
            print(f"  {done_moves}/{steps} moves, {episodes} episodes, ε {eps:.2f}, {time.time() - t0:.0f} s; "
                  f"goal in the last {len(goals)} (exploring): {np.mean(goals):.2f}", file=sys.stderr)
            goals, next_log = [], next_log + 200
    return net, time.time() - t0, episodes


def evaluate(scene, net, seeds, threads):
    """Greedy moves on seeds 0 … seeds−1, each environment's first episode: the outcomes' names."""
    vec = tacksim.VecEnv(scene, seeds, threads=threads, action="maze", observation="dict",
                         plan=tacksim.empty_policy(scene))
    obs, _ = vec.reset(seed=list(range(seeds)))
    outcome = np.full(seeds, -1)
    while (outcome < 0).any():
        act = masked_greedy(net, features(obs), allowed(obs["boat"][:, 11], max_tacks_of(obs, scene)))
        obs, _, term, trunc, info = vec.step(act)
        ended = (term | trunc) & (outcome < 0)
        outcome[ended] = info["outcome_code"][ended]
    return np.array([tacksim.OUTCOMES[c] for c in outcome])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenes", nargs="*", help="scene files (default: every scene of scenes/suite)")
    ap.add_argument("--steps", type=int, default=200000, help="training moves per scene")
    ap.add_argument("--envs", type=int, default=32, help="environments stepped together while training")
    ap.add_argument("--threads", type=int, default=0, help="tacksim's threads (0: one per core)")
    ap.add_argument("--seed", type=int, default=0, help="training seed (network, exploration, episodes)")
    ap.add_argument("--eval-seeds", type=int, default=1000, help="evaluation seeds 0 … N−1, as tacksim suite's")
    ap.add_argument("--out", required=True, help="output directory (suite.csv)")
    args = ap.parse_args()
    torch.set_num_threads(1)  # a small network: the cores go to tacksim's environments
    files = args.scenes or sorted(glob.glob(os.path.join(SUITE, "*.yaml")))
    tacksim.set_search_path([os.path.dirname(os.path.abspath(os.path.dirname(files[0]) or "."))])
    os.makedirs(args.out, exist_ok=True)
    rows, t_all = [], time.time()
    for f in files:
        scene = tacksim.load_scene(f)
        print(f"{scene.name}: training {args.steps} moves on {args.envs} environments", file=sys.stderr)
        net, train_s, episodes = train(scene, args.steps, args.envs, args.threads, args.seed, True)
        out = evaluate(scene, net, args.eval_seeds, args.threads)
        alone = tacksim.run_batch(scene, args.eval_seeds, 0, args.threads, policy=tacksim.empty_policy(scene))["outcome"]
        row = {"scene": scene.name, "file": f, "policy": "dqn", "episodes": len(out)}
        for key, hit in (("goal", out == "goal"), ("goal_or_adjacent", (out == "goal") | (out == "goal_adjacent")),
                         ("collision", out == "collision"), ("wall", out == "wall"), ("timeout", out == "timeout")):
            p, lo, hi = tacksim.wilson(int(hit.sum()), len(out))
            row.update({f"{key}_rate": f"{p:.4f}", f"{key}_ci_lo": f"{lo:.4f}", f"{key}_ci_hi": f"{hi:.4f}"})
        g, ga = out == "goal", alone == "goal"
        c, ca = out == "collision", alone == "collision"
        row.update({"goal_gained": int((g & ~ga).sum()), "goal_lost": int((~g & ga).sum()),
                    "collision_added": int((c & ~ca).sum()), "collision_removed": int((~c & ca).sum())})
        row["goal_p"] = tacksim.mcnemar(row["goal_gained"], row["goal_lost"])
        row["collision_p"] = tacksim.mcnemar(row["collision_added"], row["collision_removed"])
        row["train_s"] = f"{train_s:.1f}"
        rows.append(row)
        print(f"{scene.name}: trained in {train_s:.0f} s ({episodes} episodes); goal {row['goal_rate']} "
              f"[{row['goal_ci_lo']}, {row['goal_ci_hi']}], collision {row['collision_rate']} "
              f"[{row['collision_ci_lo']}, {row['collision_ci_hi']}]; against the executor alone: goal "
              f"{row['goal_gained']} gained / {row['goal_lost']} lost (p {row['goal_p']:.4g}), collision "
              f"{row['collision_added']} added / {row['collision_removed']} removed (p {row['collision_p']:.4g})")
    path = os.path.join(args.out, "suite.csv")
    tmp = os.path.join(args.out, f".suite.csv.tmp{os.getpid()}")
    with open(tmp, "w", newline="") as h:
        w = csv.DictWriter(h, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, path)
    print(f"{path}\n{time.time() - t_all:.0f} s in all")


if __name__ == "__main__":
    main()
