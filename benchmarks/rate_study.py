#!/usr/bin/python3
"""The physics rate against a 960 Hz reference: which rate gives which error (docs/physics.md).

For each rate (120, 240, 480 and the 960 Hz reference) and each of scenarios 2 and 3, a batch over
SEEDS seeds (`tacksim batch --set physics.rate_hz=R`); per seed, whether the outcome is the
reference's; the goal, goal-or-adjacent and collision rates with their Wilson 95% intervals and a
paired test (McNemar, exact) of each against the reference. Then 60 s heading holds (walls off,
gusts on and off), a replay of a real log (when ../shared/real-logs is there) and the inertia x delay grid (boat.inertia_scale x control.latency_s, GRID_SEEDS
seeds a cell), each against the reference. Writes OUT/rate_study.md and OUT/rate_study.json.

    /usr/bin/python3 benchmarks/rate_study.py [--seeds 10000] [--grid-seeds 200] [--out out/rate_study]
        [--rates 120,240,480] [--extra NAME=SET ...]

`--extra fast=physics.preset=fast` adds a setting to compare beside the rates (named NAME, with
the scene override SET). Batches already in OUT are read again, not rerun (delete OUT to redo).
"""

import argparse
import csv
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REFERENCE = 960
SCENES = {"scenario2": "scenes/scenario2_coarse.yaml", "scenario3": "scenes/scenario3_c2f.yaml"}


def wilson(k, n, z=1.959964):
    if n == 0:
        return (float("nan"), float("nan"))
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (c - h, c + h)


def mcnemar_exact(b, c):
    """Two-sided exact p of b discordant one way against c the other (binomial, p = 1/2)."""
    n = b + c
    if n == 0:
        return 1.0
    k = min(b, c)
    tail = sum(math.comb(n, i) for i in range(k + 1)) / (1 << n)  # exact integers: n may pass 1,024
    return min(1.0, 2 * tail)


def run(args, what):
    print(f"rate_study: {what}", file=sys.stderr, flush=True)
    r = subprocess.run(args, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit(f"rate_study: {' '.join(args)} failed:\n{r.stderr}")


def batch(tacksim, out, scene, seeds, sets, name):
    d = os.path.join(out, name)
    if not os.path.exists(os.path.join(d, "runs.csv")):
        cmd = [tacksim, "batch", scene, "--seeds", str(seeds), "--jobs", "2", "--out", d]
        for s in sets:
            cmd += ["--set", s]
        run(cmd, f"batch {name}")
    with open(os.path.join(d, "runs.csv")) as f:
        return {int(r["seed"]): r["outcome"] for r in csv.DictReader(f)}


def rates_of(outcomes):
    n = len(outcomes)
    out = {}
    for name, test in (("goal", lambda o: o == "goal"), ("goal_or_adjacent", lambda o: o in ("goal", "goal_adjacent")),
                       ("collision", lambda o: o == "collision"), ("wall", lambda o: o == "wall")):
        k = sum(1 for o in outcomes.values() if test(o))
        out[name] = {"k": k, "n": n, "rate": k / n, "ci95": wilson(k, n)}
    return out


def paired(a, b, test):
    """McNemar of indicator `test` between runs a and b of the same seeds."""
    only_a = sum(1 for s in a if test(a[s]) and not test(b[s]))
    only_b = sum(1 for s in a if test(b[s]) and not test(a[s]))
    return {"only_this": only_a, "only_reference": only_b, "p": mcnemar_exact(only_a, only_b)}


def hold_track(tacksim, out, sets, name):
    d = os.path.join(out, name)
    if not os.path.exists(os.path.join(d, "trajectory.csv")):
        cmd = [tacksim, "hold", "scenes/testbed.yaml", "--heading-deg", "45", "--duration-s", "60", "--seed", "0",
               "--set", "pool.walls=false", "--out", d]
        for s in sets:
            cmd += ["--set", s]
        run(cmd, f"hold {name}")
    with open(os.path.join(d, "trajectory.csv")) as f:
        return [(float(r["t"]), float(r["x"]), float(r["y"]), float(r["yaw"])) for r in csv.DictReader(f)]


def track_error(a, b):
    """Largest and final horizontal distance between two tracks logged at the same times."""
    by_t = {round(t, 6): (x, y) for t, x, y, _ in b}
    errs = [math.hypot(x - by_t[round(t, 6)][0], y - by_t[round(t, 6)][1]) for t, x, y, _ in a if round(t, 6) in by_t]
    return {"max_m": max(errs), "final_m": errs[-1], "samples": len(errs)}


def replay_track(tacksim, out, log, sets, name):
    d = os.path.join(out, name)
    if not os.path.exists(os.path.join(d, "sim", "trajectory.csv")):
        cmd = [tacksim, "replay", log, "--scene", "scenes/lab2019_fitted.yaml", "--no-plot", "--out", d]
        for s in sets:
            cmd += ["--set", s]
        run(cmd, f"replay {name}")
    with open(os.path.join(d, "sim", "trajectory.csv")) as f:
        track = [(float(r["t"]), float(r["x"]), float(r["y"]), float(r["yaw"])) for r in csv.DictReader(f)]
    w = os.path.join(out, name + "_windows")
    if not os.path.exists(os.path.join(w, "report.json")):
        cmd = [tacksim, "replay", log, "--scene", "scenes/lab2019_fitted.yaml", "--no-plot", "--window-s", "5",
               "--jobs", "2", "--out", w]
        for s in sets:
            cmd += ["--set", s]
        run(cmd, f"replay {name} in 5 s windows")
    with open(os.path.join(w, "report.json")) as f:
        windows = json.load(f)["windows"]
    return track, windows["end_position_error_m"]["median"]


def sweep(tacksim, out, scene, seeds, sets, name):
    d = os.path.join(out, name)
    if not os.path.exists(os.path.join(d, "sweep.csv")):
        cmd = [tacksim, "sweep", scene, "--set", "boat.inertia_scale=0.5,1,2,4", "--set", "control.latency_s=0,0.1,0.2,0.4",
               "--seeds", str(seeds), "--jobs", "2", "--out", d]
        for s in sets:
            cmd += ["--set", s]
        run(cmd, f"sweep {name}")
    with open(os.path.join(d, "sweep.csv")) as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=10000)
    ap.add_argument("--grid-seeds", type=int, default=200)
    ap.add_argument("--rates", default="120,240,480")
    ap.add_argument("--extra", action="append", default=[], help="NAME=KEY=VALUE: another setting beside the rates")
    ap.add_argument("--out", default="out/rate_study")
    ap.add_argument("--tacksim", default=os.path.join(ROOT, "build/cli/tacksim"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    out = os.path.abspath(a.out)
    settings = [(f"{r}hz", [f"physics.rate_hz={r}"]) for r in a.rates.split(",")]
    settings += [(e.split("=", 1)[0], [e.split("=", 1)[1]]) for e in a.extra]
    reference = (f"{REFERENCE}hz", [f"physics.rate_hz={REFERENCE}"])
    result = {"seeds": a.seeds, "grid_seeds": a.grid_seeds, "reference": reference[0], "scenarios": {}, "hold": {},
              "grid": {}}

    for key, scene in SCENES.items():
        ref = batch(a.tacksim, out, scene, a.seeds, reference[1], f"{key}_{reference[0]}")
        rows = {reference[0]: {"rates": rates_of(ref)}}
        for name, sets in settings:
            runs = batch(a.tacksim, out, scene, a.seeds, sets, f"{key}_{name}")
            same = sum(1 for s in ref if runs[s] == ref[s])
            rows[name] = {
                "rates": rates_of(runs),
                "same_outcome": {"k": same, "n": len(ref), "rate": same / len(ref), "ci95": wilson(same, len(ref))},
                "paired_goal": paired(runs, ref, lambda o: o == "goal"),
                "paired_collision": paired(runs, ref, lambda o: o == "collision"),
            }
        result["scenarios"][key] = rows

    for gusts in ("on", "off"):
        g = [] if gusts == "on" else ["wind.gusts.enabled=false"]
        ref = hold_track(a.tacksim, out, reference[1] + g, f"hold_gusts_{gusts}_{reference[0]}")
        result["hold"][gusts] = {name: track_error(hold_track(a.tacksim, out, sets + g, f"hold_gusts_{gusts}_{name}"), ref)
                                 for name, sets in settings}

    logs = os.path.join(os.path.dirname(ROOT), "shared", "real-logs")
    if os.path.isdir(logs):  # a replay of a real log, driven by its recorded commands
        log = os.path.join(logs, "pool-2019-07121445.csv")
        ref, ref_windows = replay_track(a.tacksim, out, log, reference[1], f"replay_{reference[0]}")
        result["replay_window_median_end_error_m"] = {reference[0]: ref_windows}
        for name, sets in settings:
            track, windows = replay_track(a.tacksim, out, log, sets, f"replay_{name}")
            result.setdefault("replay", {})[name] = track_error(track, ref)
            result["replay_window_median_end_error_m"][name] = windows

    ref = sweep(a.tacksim, out, SCENES["scenario3"], a.grid_seeds, reference[1], f"grid_{reference[0]}")
    for name, sets in settings:
        cells = sweep(a.tacksim, out, SCENES["scenario3"], a.grid_seeds, sets, f"grid_{name}")
        diffs = []
        for c, r in zip(cells, ref):
            for metric in ("goal_or_adjacent_rate", "collision_rate"):
                diffs.append(abs(float(c[metric]) - float(r[metric])))
        inside = sum(1 for c, r in zip(cells, ref)
                     if float(r["goal_or_adjacent_ci_lo"]) <= float(c["goal_or_adjacent_rate"]) <= float(r["goal_or_adjacent_ci_hi"]))
        result["grid"][name] = {"cells": len(cells), "max_abs_rate_difference": max(diffs),
                                "goal_or_adjacent_inside_reference_ci": inside}

    with open(os.path.join(out, "rate_study.json"), "w") as f:
        json.dump(result, f, indent=2)
    md = [f"Reference: {reference[0]}; {a.seeds} seeds a scenario; grid {a.grid_seeds} seeds a cell.", ""]
    md.append("| scenario | setting | goal rate (95% CI) | collision rate (95% CI) | same outcome as 960 Hz | "
              "paired goal p | paired collision p |")
    md.append("|---|---|---|---|---|---|---|")
    for key, rows in result["scenarios"].items():
        for name, r in rows.items():
            g, c = r["rates"]["goal"], r["rates"]["collision"]
            same = r.get("same_outcome")
            md.append(f"| {key} | {name} | {g['rate']:.4f} ({g['ci95'][0]:.4f}-{g['ci95'][1]:.4f}) | "
                      f"{c['rate']:.4f} ({c['ci95'][0]:.4f}-{c['ci95'][1]:.4f}) | "
                      + (f"{same['rate']:.4f} ({same['ci95'][0]:.4f}-{same['ci95'][1]:.4f})" if same else "—") + " | "
                      + (f"{r['paired_goal']['p']:.3f}" if same else "—") + " | "
                      + (f"{r['paired_collision']['p']:.3f}" if same else "—") + " |")
    md += ["", "| 60 s hold, walls off | setting | largest position error | final position error |", "|---|---|---|---|"]
    for gusts, rows in result["hold"].items():
        for name, e in rows.items():
            md.append(f"| gusts {gusts} | {name} | {1000 * e['max_m']:.2f} mm | {1000 * e['final_m']:.2f} mm |")
    for name, e in result.get("replay", {}).items():
        md.append(f"| replay of pool-2019-07121445 (lab2019_fitted) | {name} | {1000 * e['max_m']:.2f} mm | "
                  f"{1000 * e['final_m']:.2f} mm |")
    if "replay_window_median_end_error_m" in result:
        md += ["", "| 5 s windows of pool-2019-07121445 against the real log | setting | median end-position error |",
               "|---|---|---|"]
        for name, e in result["replay_window_median_end_error_m"].items():
            md.append(f"| lab2019_fitted | {name} | {1000 * e:.1f} mm |")
    md += ["", "| inertia x delay grid | setting | largest rate difference | cells inside the reference's goal-or-adjacent CI |",
           "|---|---|---|---|"]
    for name, g in result["grid"].items():
        md.append(f"| scenario 3 | {name} | {g['max_abs_rate_difference']:.3f} | "
                  f"{g['goal_or_adjacent_inside_reference_ci']} of {g['cells']} |")
    with open(os.path.join(out, "rate_study.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))
    print(f"{out}/rate_study.md\n{out}/rate_study.json")


if __name__ == "__main__":
    main()
