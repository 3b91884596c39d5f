#!/usr/bin/python3
"""tacksim's pictures, drawn with matplotlib (Debian's python3-matplotlib).

    tacksim_plot.py heatmap   sweep.csv                       --out F.png [--metric COLUMN] [--keys K1,K2]
    tacksim_plot.py learning  train.csv [train2.csv ...]      --out F.png
    tacksim_plot.py polar     polar.csv                       --out F.png
    tacksim_plot.py trajectories run1.csv [run2.csv ...] --scene-json scene.json --out F.png
    tacksim_plot.py error     error.csv                       --out F.png   (tacksim compare)
    tacksim_plot.py campaign  validation.csv                  --out F.png   (tacksim validate)
    tacksim_plot.py fit       fit.json                        --out F.png   (tacksim fit)
    tacksim_plot.py suite     suite.csv [suite2.csv ...]      --out F.png   (tacksim suite, deep_baseline.py)

`tacksim plot KIND INPUT... --out F.png` calls this script (and writes the scene JSON for
trajectory overlays); commands that make such data take --plot. Files are written to a
temporary name and renamed, so a failure leaves no partial PNG.
"""

import argparse
import csv
import json
import math
import os
import signal
import stat
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
from matplotlib.patches import Circle, Polygon, Rectangle  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def save(fig, out):
    """Writes the figure all-or-nothing, under tacksim's temporary name (.NAME.tmpPID.png, which a
    later tacksim run removes if this process is killed), and never over anything but a file."""
    if os.path.lexists(out) and not stat.S_ISREG(os.lstat(out).st_mode):
        bad_input(f"{out}: is not a regular file; tacksim replaces only regular files")
    head, name = os.path.split(out)
    tmp = os.path.join(head, f".{name}.tmp{os.getpid()}{os.path.splitext(name)[1]}")
    try:
        fig.savefig(tmp, dpi=130, bbox_inches="tight", format="png")
        os.replace(tmp, out)
    except OSError as e:
        bad_input(f"{out}: cannot write file: {e.strerror}")
    finally:
        plt.close(fig)
        if os.path.lexists(tmp):
            os.unlink(tmp)


def bad_input(message):
    """Bad input: one line on stderr and exit status 2 (tacksim passes the line on)."""
    print(message, file=sys.stderr)
    sys.exit(2)


UNITS = [("_mps2", "m/s²"), ("_mps", "m/s"), ("_deg_s", "°/s"), ("_deg", "°"), ("_rad", "rad"), ("_hz", "Hz"),
         ("_kg", "kg"), ("_m2", "m²"), ("_m3", "m³"), ("_m", "m"), ("_s", "s")]


def axis_name(key):
    """A readable axis name with its unit: control.latency_s -> 'control latency (s)'."""
    leaf = key.split(".")[-1]
    if key.endswith("_scale"):
        return key.replace("_scale", "").replace(".", " ").replace("_", " ") + " (×)"
    for suffix, unit in UNITS:
        if leaf.endswith(suffix):
            return key[: -len(suffix)].replace(".", " ").replace("_", " ") + f" ({unit})"
    return key.replace(".", " ").replace("_", " ")


def percent(v):
    """A rate as a label that never rounds a non-zero rate to 0%: 0%, 0.5%, 2.5%, 92%, 100%."""
    text = f"{100 * v:.1f}"
    return (text[:-2] if text.endswith(".0") else text) + "%"


def colour_span(values, rate, vmin=None, vmax=None):
    """A heatmap's colour scale: a rate's spans 0-100% whatever the data, so that cells whose
    intervals overlap look alike; another metric's spans its data. vmin/vmax (percent for a rate)
    set either end."""
    if vmin is not None and vmax is not None and not vmin < vmax:
        bad_input(f"--vmin {vmin:g} --vmax {vmax:g}: needs vmin < vmax")
    if rate:
        lo, hi = 0.0, 1.0
    else:
        lo, hi = (min(values), max(values)) if values else (0.0, 1.0)
    k = 0.01 if rate else 1.0
    lo = k * vmin if vmin is not None else lo
    hi = k * vmax if vmax is not None else hi
    if hi - lo < 1e-12:
        lo, hi = lo - 0.5 * (abs(lo) or 1), hi + 0.5 * (abs(hi) or 1)
    return lo, hi


def heatmap(args):
    rows = read_csv(args.inputs[0])
    if not rows:
        bad_input(f"{args.inputs[0]}: no rows")
    columns = list(rows[0].keys())
    keys = args.keys.split(",") if args.keys else columns[:2]
    metric = args.metric or "goal_or_adjacent_rate"
    for c in keys + [metric]:
        if c not in rows[0]:
            bad_input(f"{args.inputs[0]}: no column '{c}'; its columns: {', '.join(columns)}")
    if len(keys) != 2:
        bad_input(f"--keys: two columns, K1,K2 (got {args.keys})")
    xs = sorted({float(r[keys[0]]) for r in rows})
    ys = sorted({float(r[keys[1]]) for r in rows})
    grid = [[math.nan] * len(xs) for _ in ys]
    ci = {}
    stem = metric[: -len("_rate")] if metric.endswith("_rate") else None
    for r in rows:
        v = r[metric]
        j, i = ys.index(float(r[keys[1]])), xs.index(float(r[keys[0]]))
        grid[j][i] = float(v) if v != "" else math.nan
        if stem and r.get(stem + "_ci_lo", "") != "" and r.get(stem + "_ci_hi", "") != "":
            ci[(j, i)] = (float(r[stem + "_ci_lo"]), float(r[stem + "_ci_hi"]))
    rate = metric.endswith("_rate")
    values = [v for row in grid for v in row if not math.isnan(v)]
    lo, hi = colour_span(values, rate, args.vmin, args.vmax)
    fig, ax = plt.subplots(figsize=(1.6 * len(xs) + 3.0, 1.1 * len(ys) + 2))
    im = ax.imshow(grid, origin="lower", cmap="viridis", aspect="auto", vmin=lo, vmax=hi)
    for j, row in enumerate(grid):
        for i, v in enumerate(row):
            if math.isnan(v):
                continue
            dark = min(max((v - lo) / (hi - lo), 0.0), 1.0) < 0.6
            label = percent(v) if rate else f"{v:.3g}"
            if (j, i) in ci:
                label += f"\n[{percent(ci[(j, i)][0])}–{percent(ci[(j, i)][1])}]"
            ax.text(i, j, label, ha="center", va="center", color="white" if dark else "black", fontsize=9)
    ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs])
    ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys])
    ax.set_xlabel(axis_name(keys[0]), fontsize=10)
    ax.set_ylabel(axis_name(keys[1]), fontsize=10)
    n = rows[0].get("episodes", "?")
    name = metric.replace("_rate", " rate").replace("_", " ")
    ax.set_title(args.title or f"{name} ({n} episodes a cell" + (", Wilson 95% interval" if ci else "") + ")", fontsize=10)
    bar = fig.colorbar(im, ax=ax)
    if rate:
        bar.ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: percent(v)))
    bar.set_label(name + (" (%)" if rate else ""))
    save(fig, args.out)


def learning(args):
    fig, ax = plt.subplots(figsize=(7, 4))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, path in enumerate(args.inputs):
        # the log's rates are over full windows of 50 episodes only (empty before): no point of
        # the curve averages fewer episodes than the axis says.
        rows = [r for r in read_csv(path) if r["goal_rate"] != "" and r["collision_rate"] != ""]
        if not rows:
            sys.exit(f"plot learning: {path}: no rates (they start at the 50th episode: train more)")
        ep = [int(r["episode"]) for r in rows]
        label = os.path.splitext(os.path.basename(path))[0]
        colour = colours[k % len(colours)]  # one colour a file; the line style tells the rate
        ax.plot(ep, [float(r["goal_rate"]) for r in rows], color=colour, ls="-", label=f"{label}: goal rate")
        ax.plot(ep, [float(r["collision_rate"]) for r in rows], color=colour, ls="--", label=f"{label}: collision rate")
    ax.set_xlabel("training episode (rates from the 50th on)", fontsize=10)
    ax.set_ylabel("rate over the last 50 episodes", fontsize=10)
    ax.set_ylim(0, 1)
    ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: percent(v)))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=9)
    ax.set_title(args.title or "learning curves")
    save(fig, args.out)


def polar(args):
    rows = [r for r in read_csv(args.inputs[0])]
    twa = [math.radians(float(r["twa_deg"])) for r in rows]
    speed = [max(0.0, float(r["speed_mps"])) for r in rows]
    fig = plt.figure(figsize=(5, 6))
    ax = fig.add_subplot(projection="polar")
    ax.set_theta_zero_location("N")
    ax.set_theta_direction(-1)
    ax.set_thetamin(0)
    ax.set_thetamax(180)
    ax.plot(twa, speed, "o-", ms=3)
    best = max(range(len(rows)), key=lambda i: speed[i] * math.cos(twa[i]))
    ax.plot([twa[best]], [speed[best]], "r*", ms=12, label=f"best VMG upwind: {math.degrees(twa[best]):.0f}°")
    ax.set_title(args.title or "boat speed (m/s) against true wind angle")
    # below the half-disc, clear of the data
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.02), fontsize=9, frameon=False)
    save(fig, args.out)


def trajectories(args):
    if not args.scene_json:
        bad_input("trajectories: --scene-json is required")
    with open(args.scene_json) as f:
        scene = json.load(f)
    w, l = scene["pool"]["width_m"], scene["pool"]["length_m"]
    fig, ax = plt.subplots(figsize=(5.5, 6.5))
    ax.add_patch(Rectangle((0, 0), w, l, fill=False, lw=1.5, color="0.3"))
    def shape(o, cx, cy, **style):
        if o["shape"] == "box":
            sx, sy = o["size_m"]
            yaw = math.radians(o.get("yaw_deg", 0.0))
            c, s = math.cos(yaw), math.sin(yaw)
            pts = [(cx + c * dx - s * dy, cy + s * dx + c * dy)
                   for dx, dy in ((-sx / 2, -sy / 2), (sx / 2, -sy / 2), (sx / 2, sy / 2), (-sx / 2, sy / 2))]
            ax.add_patch(Polygon(pts, **style))
        else:
            ax.add_patch(Circle((cx, cy), o["radius_m"], **style))

    moving = {}  # obstacle index: its motion, for the tracks' obstacle<i>_x, _y columns
    for i, o in enumerate(scene.get("obstacles", [])):
        cx, cy = o["center_m"]
        m = o.get("motion", {})
        if m.get("kind", "none") == "none":
            shape(o, cx, cy, color="black")
            continue
        moving[i] = o
        # a moving obstacle: its route dotted, its shape outlined where it starts
        if m["kind"] == "circle":
            r, ph = m["radius_m"], math.radians(m.get("phase_deg", 0.0))
            ax.add_patch(Circle((cx, cy), r, fill=False, ls=":", lw=1, color="tab:brown"))
            cx, cy = cx + r * math.cos(ph), cy + r * math.sin(ph)
        else:
            wp = m.get("waypoints_m", [])
            xs = [cx] + wp[0::2]
            ys = [cy] + wp[1::2]
            if m.get("repeat") == "loop":
                xs, ys = xs + xs[:1], ys + ys[:1]
            ax.plot(xs, ys, ":", lw=1, color="tab:brown")
        shape(o, cx, cy, fill=False, lw=1.2, ls="--", color="tab:brown")
    if moving:
        ax.plot([], [], ":", color="tab:brown", label="moving obstacle's route")
    gx, gy = scene["goal"]["position_m"]
    ax.add_patch(Circle((gx, gy), scene["goal"]["radius_m"], fill=False, color="green", lw=2))
    for b in scene["wind"].get("blowers", []):
        bx, by = b["position_m"][0], b["position_m"][1]
        d = math.radians(b["direction_deg"])
        ax.annotate("", xy=(bx + 0.5 * math.cos(d), min(by, l) + 0.5 * math.sin(d)), xytext=(bx, min(by, l)),
                    arrowprops=dict(arrowstyle="->", color="tab:blue"))
    styles = ["-", "--", ":", "-."]
    labels = [args.labels[k] if k < len(args.labels) else os.path.basename(os.path.dirname(os.path.abspath(p)))
              for k, p in enumerate(args.inputs)]
    # labels in groups ("scenario 2, seed 0": the words before the comma) take a line style per
    # group and a colour per track, so that the groups read apart without colour; otherwise each
    # track its own dash and width, the first drawn widest, so that tracks that coincide stay apart.
    grouped = any("," in label for label in labels)
    groups = list(dict.fromkeys(label.split(",")[0] for label in labels))
    for k, path in enumerate(args.inputs):
        rows = [r for r in read_csv(path) if r.get("x", "") != "" and r.get("y", "") != ""]
        x = [float(r["x"]) for r in rows]
        y = [float(r["y"]) for r in rows]
        label = labels[k]
        if grouped:
            line, = ax.plot(x, y, lw=1.6, ls=styles[groups.index(label.split(",")[0]) % len(styles)], label=label,
                            zorder=3 + k)
        else:
            line, = ax.plot(x, y, lw=2.2 - 0.5 * min(k, 3), ls=styles[k % len(styles)], label=label, zorder=3 + k)
        ax.plot(x[:1], y[:1], "o", color=line.get_color(), ms=6, mfc="white", zorder=5 + k)  # start
        ax.plot(x[-1:], y[-1:], "x", color=line.get_color(), ms=7, mew=2, zorder=5 + k)  # end
        for i, o in moving.items():  # where the moving obstacles went in this run, and where they ended
            cols = (f"obstacle{i}_x", f"obstacle{i}_y")
            path = [(float(r[cols[0]]), float(r[cols[1]])) for r in rows if r.get(cols[0], "") != ""]
            if path:
                ax.plot([p[0] for p in path], [p[1] for p in path], lw=1.2, color=line.get_color(), alpha=0.6,
                        zorder=2 + k)
                shape(o, path[-1][0], path[-1][1], color="tab:brown", alpha=0.8, zorder=2 + k)
    removed = []  # a real log's samples its cleaning removed (tacksim plot trajectories writes them)
    for path in args.removed:
        removed += [(float(r["x"]), float(r["y"])) for r in read_csv(path)]
    if removed:
        ax.plot([p[0] for p in removed], [p[1] for p in removed], "x", color="0.35", ms=4, mew=1,
                label=f"removed by cleaning ({len(removed)})", zorder=2)
    ax.set_xlim(-0.2, w + 0.2)
    ax.set_ylim(-0.2, l + 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m), toward the blowers")
    ax.set_title(args.title or scene.get("name", ""))
    ax.plot([], [], "o", color="0.3", mfc="white", label="start")
    ax.plot([], [], "x", color="0.3", mew=2, label="end")
    if len(args.inputs) <= 12:
        ax.legend(fontsize=9, loc="lower right")
    save(fig, args.out)


# the outcomes a batch's summary.json rates, in the order drawn.
RATES = [("goal", "goal"), ("goal_or_adjacent", "goal or adjacent"), ("collision_free", "collision-free"),
         ("collision", "collision"), ("wall", "wall"), ("timeout", "timeout")]


def rates(args):
    # one group of bars per outcome, one bar per batch (its summary.json), each with its Wilson 95%
    # interval; batches told apart by hatching as well as colour.
    batches = []
    for k, path in enumerate(args.inputs):
        f = os.path.join(path, "summary.json") if os.path.isdir(path) else path
        if not os.path.isfile(f):
            bad_input(f"{path}: no summary.json (a tacksim batch --out folder, or its summary.json)")
        try:
            with open(f) as h:
                j = json.load(h)
            r = j["rates"]
        except (ValueError, KeyError, TypeError):
            bad_input(f"{f}: not a batch's summary.json (no rates)")
        label = args.labels[k] if k < len(args.labels) else os.path.basename(os.path.dirname(os.path.abspath(f)))
        batches.append((f"{label} ({j.get('episodes', '?')} episodes)", r))
    shown = [(key, name) for key, name in RATES if any(key in r for _, r in batches)]
    fig, ax = plt.subplots(figsize=(max(6.5, 0.5 * len(shown) * len(batches) + 2.5), 4.5))
    hatches = ["", "//", "..", "xx", "\\\\", "--"]
    w = 0.8 / len(batches)
    for b, (label, r) in enumerate(batches):
        xs, ps, lo, hi = [], [], [], []
        for i, (key, _) in enumerate(shown):
            if key not in r:
                continue
            p, (a, c) = r[key]["rate"], r[key]["ci95"]
            xs.append(i - 0.4 + w * (b + 0.5))
            ps.append(p)
            lo.append(p - a)
            hi.append(c - p)
        ax.bar(xs, ps, w * 0.92, yerr=[lo, hi], capsize=3, label=label, hatch=hatches[b % len(hatches)],
               edgecolor="0.2", lw=0.6, error_kw=dict(lw=1))
        for x, p, up in zip(xs, ps, hi):  # the value above its interval
            ax.text(x, p + up + 0.01, percent(p), ha="center", va="bottom", fontsize=7,
                    rotation=90 if len(batches) > 3 else 0)
    ax.set_xticks(range(len(shown)), [name for _, name in shown], fontsize=9)
    ax.set_ylim(0, 1.18)
    ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: percent(v) if v <= 1 else ""))
    ax.set_ylabel("share of episodes (bars: Wilson 95% interval)", fontsize=9)
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=8, loc="upper right")
    ax.set_title(args.title or "outcomes", fontsize=10)
    save(fig, args.out)


def error(args):
    rows = read_csv(args.inputs[0])
    t = [float(r["t"]) for r in rows]
    e = [float(r["error_m"]) for r in rows]
    # millimetres when the errors are below 10 cm: "4.7 mm", not "0.005 m".
    mm = bool(e) and max(e) < 0.1
    k, unit = (1000.0, "mm") if mm else (1.0, "m")
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(t, [k * x for x in e], lw=1)
    if e:
        rmse = math.sqrt(sum(x * x for x in e) / len(e))
        ax.axhline(k * rmse, color="tab:red", ls="--", lw=1, label=f"RMSE {k * rmse:.3g} {unit}")
        ax.legend(fontsize=9)
    ax.set_xlabel("t (s, sim clock)", fontsize=10)
    ax.set_ylabel(f"position error ({unit})", fontsize=10)
    ax.grid(alpha=0.3)
    ax.set_title(args.title or "real against sim, after the time shift")
    save(fig, args.out)


def campaign(args):
    rows = read_csv(args.inputs[0])
    names = [r["name"] for r in rows]
    fig, ax = plt.subplots(figsize=(max(6, 0.6 * len(rows) + 2), 4.5))
    xs = range(len(rows))
    val = lambda r, k: float(r[k]) if r[k] != "" else math.nan
    ax.bar([x - 0.2 for x in xs], [val(r, "position_rmse_m") for r in rows], 0.4, label="position RMSE")
    ax.bar([x + 0.2 for x in xs], [val(r, "frechet_m") for r in rows], 0.4, label="Fréchet")
    ax.set_xticks(list(xs), names, rotation=30, ha="right", fontsize=9)
    ax.set_ylabel("m")
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=8)
    ax.set_title(args.title or f"sim against real, {len(rows)} runs")
    save(fig, args.out)


def fit(args):
    with open(args.inputs[0]) as f:
        j = json.load(f)
    profiles = j.get("profiles", [])
    motion = j.get("motion")
    panels = 1 + (1 if profiles else 0) + (1 if motion else 0)
    rows = 2 if motion and "speed_1s_histogram" in motion["real"] else 1
    fig, axes = plt.subplots(rows, panels if rows == 1 else 3, figsize=(5.2 * (panels if rows == 1 else 3), 4 * rows),
                             squeeze=False)
    top = list(axes[0])
    ax = top[0]
    hist = [h["objective"] for h in j["history"]]
    best = [min(hist[: i + 1]) for i in range(len(hist))]
    ax.plot(range(1, len(hist) + 1), hist, ".", ms=3, color="0.6", label="evaluation")
    ax.plot(range(1, len(hist) + 1), best, "-", color="tab:blue", label="best so far")
    ax.axhline(j["before"]["objective"], color="tab:red", ls="--", lw=1, label="the base scene")
    ax.set_xlabel("evaluation")
    ax.set_ylabel("objective (weighted sum of its terms)")
    ax.set_title("objective history (fit on all logs)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    k = 1
    if profiles:
        ax = top[k]
        k += 1
        for prof, par in zip(profiles, j["parameters"]):
            lo, hi = par["low"], par["high"]
            u = [(q["value"] - lo) / (hi - lo) for q in prof["points"]]
            ax.plot(u, [q["objective"] for q in prof["points"]], "o-", ms=3, label=prof["key"])
        ax.set_xlabel("parameter across its bounds (0 = low, 1 = high)")
        ax.set_ylabel("objective, the others at the fit")
        ax.set_title("profiles", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    runs = [("real", "real", "black"), ("sim_before", "sim, base", "tab:red"), ("sim_after", "sim, fitted", "tab:blue")]
    if motion:
        ax = top[k]
        stats = [("speed_1s_median_mps", "median 1 s speed (m/s)"), ("speed_1s_p90_mps", "p90 1 s speed (m/s)"),
                 ("share_within_45deg_of_upwind", "share near upwind"), ("share_reaching_90deg", "hard rudder: 90° in 8 s")]
        xs = range(len(stats))
        for off, (key, label, colour) in zip([-0.27, 0.0, 0.27], runs):
            vals = [motion[key][s] if motion[key][s] is not None else math.nan for s, _ in stats]
            ax.bar([x + off for x in xs], vals, 0.27, label=label, color=colour, alpha=0.8)
        ax.set_xticks(list(xs), [l for _, l in stats], rotation=20, ha="right", fontsize=8)
        ax.set_title(f"motion over {motion['window_s']:g} s windows", fontsize=10)
        ax.grid(alpha=0.3, axis="y")
        ax.legend(fontsize=8)
    for extra in top[k + 1:]:
        extra.axis("off")
    if rows == 2:
        low = list(axes[1])
        for ax, name, unit, bin_key in [(low[0], "speed_1s_histogram", "1 s speed (m/s)", "bin_mps"),
                                        (low[1], "turn_rate_1s_histogram", "1 s turn rate (rad/s)", "bin_rps")]:
            for key, label, colour in runs:
                h = motion[key][name]
                edges = [h[bin_key] * i for i in range(len(h["shares"]) + 1)]
                ax.stairs(h["shares"], edges, label=label, color=colour, lw=1.5)
            ax.set_xlabel(unit + " (last bin: and above)")
            ax.set_ylabel("share of samples")
            ax.set_title(name.replace("_", " ").replace("1s", "over 1 s"), fontsize=10)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
        ax = low[2]
        for i, (real, before, after) in enumerate(zip(motion["real"]["examples"], motion["sim_before"]["examples"],
                                                      motion["sim_after"]["examples"])):
            for track, (key, label, colour) in zip([real, before, after], runs):
                ax.plot(track["x_m"], track["y_m"], color=colour, lw=1.3 if key == "real" else 1.0,
                        label=label if i == 0 else None, ls="-" if key != "sim_before" else "--")
            ax.plot(real["x_m"][:1], real["y_m"][:1], "o", color="black", ms=4)
            ax.annotate(f"{real['log']} @ {real['start_s']:.0f} s", (real["x_m"][0], real["y_m"][0]), fontsize=6,
                        xytext=(3, 3), textcoords="offset points")
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m), toward the blowers")
        ax.set_title(f"{motion['window_s']:g} s windows from the logs' states (start: dot)", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(args.title or f"tacksim fit: {len(j['logs'])} log(s), objective {j['before']['objective']:.3f} -> {j['after']['objective']:.3f}", fontsize=11)
    fig.tight_layout()
    save(fig, args.out)


def suite(args):
    # tacksim suite's suite.csv: per scene, one bar per policy for the goal rate (top) and the
    # collision rate (bottom), each with its Wilson 95% interval; policies told apart by hatching.
    rows = []  # suite.csv files side by side (tacksim suite's, examples/deep_baseline.py's)
    for path in args.inputs:
        more = read_csv(path)
        if not more or "policy" not in more[0] or "goal_rate" not in more[0]:
            bad_input(f"{path}: not a tacksim suite.csv (no policy, goal_rate columns)")
        rows += more
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    policies = list(dict.fromkeys(r["policy"] for r in rows))
    names = {"executor": "executor alone (untrained)", "coarse": "coarse (trained)", "c2f": "coarse-to-fine (trained)",
             "moving": "moving-obstacle table (trained)",
             "dqn": "DQN (examples/deep_baseline.py)"}
    fig, axes = plt.subplots(2, 1, figsize=(max(7.0, 1.3 * len(scenes) * len(policies) / 2 + 2), 6.5), sharex=True)
    hatches = ["", "//", "..", "xx", "\\\\", "++"]
    w = 0.8 / len(policies)
    for ax, (key, title) in zip(axes, [("goal", "goal rate"), ("collision", "collision rate")]):
        for b, pol in enumerate(policies):
            xs, ps, lo, hi = [], [], [], []
            for i, sc in enumerate(scenes):
                r = next((r for r in rows if r["scene"] == sc and r["policy"] == pol), None)
                if r is None:
                    continue
                p, a, c = float(r[f"{key}_rate"]), float(r[f"{key}_ci_lo"]), float(r[f"{key}_ci_hi"])
                xs.append(i - 0.4 + w * (b + 0.5))
                ps.append(p)
                lo.append(p - a)
                hi.append(c - p)
            ax.bar(xs, ps, w * 0.92, yerr=[lo, hi], capsize=3, label=names.get(pol, pol),
                   hatch=hatches[b % len(hatches)], edgecolor="0.2", lw=0.6, error_kw=dict(lw=1))
        ax.set_ylabel(title)
        ax.set_ylim(0, 1.05)
        ax.yaxis.set_major_formatter(matplotlib.ticker.PercentFormatter(1.0))
        ax.grid(axis="y", alpha=0.3)
    axes[1].set_xticks(range(len(scenes)))
    axes[1].set_xticklabels([s.removeprefix("suite_").replace("_", " ") for s in scenes], rotation=15)
    handles, labels = axes[0].get_legend_handles_labels()  # above the bars, clear of them
    fig.legend(handles, labels, loc="upper center", ncol=len(policies), fontsize=8, frameon=False,
               bbox_to_anchor=(0.5, 0.95))
    n = rows[0]["episodes"]
    fig.suptitle(args.title or f"tacksim suite: {n} seeds per scene and policy (Wilson 95% intervals)", fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.92))
    save(fig, args.out)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("kind", choices=["heatmap", "learning", "polar", "trajectories", "error", "campaign", "fit", "rates",
                                      "suite"])
    p.add_argument("inputs", nargs="+")
    p.add_argument("--out", required=True)
    p.add_argument("--metric")
    p.add_argument("--keys", help="heatmap: the two swept columns, K1,K2 (default: the first two)")
    p.add_argument("--scene-json")
    p.add_argument("--title")
    p.add_argument("--labels", nargs="*", default=[])
    p.add_argument("--removed", nargs="*", default=[], help="trajectories: CSVs (x,y) of samples to mark as removed")
    p.add_argument("--vmin", type=float, help="heatmap: the colour scale's low end (percent for a rate)")
    p.add_argument("--vmax", type=float, help="heatmap: the colour scale's high end (percent for a rate)")
    args = p.parse_args()
    for v in (args.vmin, args.vmax):
        if v is not None and not math.isfinite(v):
            bad_input(f"--vmin/--vmax: {v}: not a finite number")
    for path in args.inputs:
        if not os.path.exists(path):
            bad_input(f"{path}: no such file")
    {"heatmap": heatmap, "learning": learning, "polar": polar, "trajectories": trajectories, "error": error, "campaign": campaign, "fit": fit, "rates": rates,
     "suite": suite}[args.kind](args)


if __name__ == "__main__":
    # SIGTERM unwinds like Ctrl-C, so that save() removes its temporary file.
    signal.signal(signal.SIGTERM, lambda sig, frame: sys.exit(128 + sig))
    main()
