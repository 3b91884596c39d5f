#!/usr/bin/env python3
"""A lock-step controller of `tacksim serve --lockstep` (docs/live.md), in its own process.

Holds a heading with a set-point every 25 ms of sim time, as `tacksim hold` does, or (--maze
SCENE) sails the scene's trained table move by move, as `tacksim run` does; prints the last
state's time, outcome and true pose (the numbers of trajectory.csv's last row, to the bit).

    tacksim serve scenes/testbed.yaml --lockstep --bind tcp://127.0.0.1:5557 &
    python3 examples/live_lockstep.py --endpoint tcp://127.0.0.1:5557 --heading-deg 45 --duration-s 60
"""

import argparse
import math
import sys

try:
    from tacksim import remote
except ImportError:  # run from the source tree beside a build
    import os
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "build", "python"))
    from tacksim import remote


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--endpoint", default="tcp://127.0.0.1:5555", help="the server's --bind")
    ap.add_argument("--seed", type=int, default=0, help="the episode's seed")
    ap.add_argument("--heading-deg", type=float, default=45.0, help="heading to hold, degrees CCW from pool +x")
    ap.add_argument("--duration-s", type=float, default=60.0, help="sim time to hold it")
    ap.add_argument("--maze", metavar="SCENE", help="sail SCENE's trained table move by move instead")
    ap.add_argument("--close", action="store_true", help="end the server afterwards (its files written)")
    a = ap.parse_args(argv)

    with remote.connect(a.endpoint) as s:
        if a.maze:
            import tacksim
            policy = tacksim.train(tacksim.load_scene(a.maze))
            st = s.reset(seed=a.seed, control="maze")
            while not st["done"]:
                m = st["maze"]
                st = s.step(move=policy.greedy(m["fine"], m["col"], m["row"], m["counter"]))
        else:
            # as tacksim hold starts: on the held heading, the run as long as asked.
            st = s.reset(seed=a.seed, overrides={"start.heading_deg": a.heading_deg, "episode.timeout_s": a.duration_s})
            while not st["done"]:
                st = s.step(heading=math.radians(a.heading_deg), duration_s=0.025)
        print(st["t"], st["outcome"], *remote.pose_tuple(st))
        if a.close:
            s.close_server()
    return 0


if __name__ == "__main__":
    sys.exit(main())
