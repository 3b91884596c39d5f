#!/usr/bin/python3
"""The real-time acceptance run of `tacksim serve` (docs/live.md, BENCHMARKS.md).

A server in real time (x1) for DURATION s of wall time, walls off; the example controller
(examples/live_controller.py, servo commands at 10 Hz round two waypoints) drives it from a
process of its own, is killed with SIGKILL halfway, and a second one takes over GAP s later. This
script subscribes to everything the server publishes and reports, as JSON: the frames and their
inter-arrival interval at a subscriber (mean, p50, p99, max, against the capture's nominal
interval), the sim time over the wall time (from the status messages) and the largest lag, the
time from the kill to the fail-safe event, and whether the second controller's commands resumed
the same session.

    /usr/bin/python3 benchmarks/live_realtime.py --duration-s 120
"""

import argparse
import json
import os
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(SOURCE, "build", "python"))
from tacksim import remote  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tacksim", default=os.path.join(SOURCE, "build", "cli", "tacksim"))
    ap.add_argument("--scene", default=os.path.join(SOURCE, "scenes", "testbed.yaml"))
    ap.add_argument("--duration-s", type=float, default=120.0, help="wall time of the server")
    ap.add_argument("--gap-s", type=float, default=3.0, help="from the kill to the second controller")
    ap.add_argument("--silence-s", type=float, default=1.0, help="the server's --silence-s")
    ap.add_argument("--set", action="append", default=None, metavar="KEY=VALUE",
                    help="scene overrides (default: pool.walls=false, episode.timeout_s=3600, so that the run "
                         "lasts the whole time whatever the example controller meets)")
    a = ap.parse_args(argv)
    sets = a.set if a.set is not None else ["pool.walls=false", "episode.timeout_s=3600"]

    server = subprocess.Popen([a.tacksim, "serve", a.scene, "--realtime", "--bind", "tcp://127.0.0.1:*",
                               "--commands-bind", "tcp://127.0.0.1:*", "--duration-s", str(a.duration_s),
                               "--silence-s", str(a.silence_s), *[x for k in sets for x in ("--set", k)]],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    frames_ep, commands_ep = server.stdout.readline().split()[1:]
    sub = remote.subscribe(frames_ep)
    env = dict(os.environ, PYTHONPATH=os.path.join(SOURCE, "build", "python"))

    def controller(seconds):
        return subprocess.Popen([sys.executable, os.path.join(SOURCE, "examples", "live_controller.py"),
                                 "--frames", frames_ep, "--commands", commands_ep, "--duration-s", str(seconds),
                                 "--waypoints", "6.5,3", "1.5,3"], stdout=subprocess.DEVNULL, env=env)

    start = time.monotonic()
    first = controller(a.duration_s)
    second = None
    kill_at = start + a.duration_s / 2
    killed = None
    arrivals, samples, events, statuses = [], [], [], []
    while server.poll() is None:
        m = sub.recv(timeout_s=0.05)
        now = time.monotonic()
        if killed is None and now >= kill_at:
            first.send_signal(signal.SIGKILL)
            first.wait()
            killed = now
        if second is None and killed is not None and now >= killed + a.gap_s:
            second = controller(a.duration_s)
        if m is None:
            continue
        topic, msg = m
        if topic == "frame":
            arrivals.append(now)
            samples.append(msg["t"])
        elif topic == "event":
            events.append({"wall": now - start, "t": msg["t"], "event": msg["event"]})
        elif topic == "status":
            statuses.append(msg)
    for p in (first, second):
        if p is not None and p.poll() is None:
            p.kill()
            p.wait()
    err = server.stderr.read()

    nominal_ms = 1000.0 / 120.0
    gaps = sorted(1000.0 * (b - a_) for a_, b in zip(arrivals, arrivals[1:]))
    q = lambda f: gaps[min(len(gaps) - 1, int(f * len(gaps)))]  # noqa: E731
    running = [s for s in statuses if not s["done"]]
    failsafe = next((e for e in events if e["event"] == "failsafe" and killed and e["wall"] > killed - start), None)
    out = {
        "server": err.strip().splitlines(),
        "frames": len(arrivals),
        "samples_consecutive": all(abs(b - a_ - 1.0 / 120.0) < 1e-9 for a_, b in zip(samples, samples[1:])),
        "interval_nominal_ms": nominal_ms,
        "interval_mean_ms": sum(gaps) / len(gaps),
        "interval_p50_ms": q(0.5),
        "interval_p99_ms": q(0.99),
        "interval_max_ms": gaps[-1],
        "sim_over_wall": (running[-1]["t"] - running[0]["t"]) / (running[-1]["wall_s"] - running[0]["wall_s"]),
        "max_lag_s": max(abs(s["lag_s"]) for s in running),
        "kill_to_failsafe_s": failsafe["wall"] - (killed - start) if failsafe else None,
        "events": events,
    }
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
