#!/usr/bin/env python3
"""A lab's host controller against `tacksim serve --realtime`, in its own process (docs/live.md).

As the testbed's host code does: motion-capture poses in, a PID on heading to the rudder and a
sheet law on the angle off the wind to the sail, servo commands out at 10 Hz. Nothing here is
tacksim's but the client (tacksim.remote); the same loop drives the real boat with the real
capture stream and radio behind those two sockets.

    tacksim serve scenes/testbed.yaml --realtime --bind tcp://127.0.0.1:5555 &
    python3 examples/live_controller.py --frames tcp://127.0.0.1:5555 --commands tcp://127.0.0.1:5556 \\
        --heading-deg 45 --duration-s 20

At the end it prints what it saw: frames, their inter-arrival interval (mean, p99), the sim time
against the wall time, the events.
"""

import argparse
import json
import math
import sys
import time

try:
    from tacksim import remote
except ImportError:  # run from the source tree beside a build
    import os
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "build", "python"))
    from tacksim import remote


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def yaw_of(body):
    # Z-Y-X Euler yaw of the quaternion (x, y, z, w).
    qx, qy, qz, qw = body["qx"], body["qy"], body["qz"], body["qw"]
    return math.atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))


class HeadingPid:
    """Rudder from heading error: kp, ki, kd on the wrapped error, the integral capped."""

    def __init__(self, kp=0.5, ki=0.2, kd=0.1, limit_rad=math.radians(35), integral_cap=4.0):
        self.kp, self.ki, self.kd, self.limit, self.cap = kp, ki, kd, limit_rad, integral_cap
        self.integral, self.last_error = 0.0, None

    def update(self, set_rad, yaw_rad, dt_s, upwind_rad=None):
        e = wrap(set_rad - yaw_rad)
        # a turn whose short way crosses the wind would stall in irons: gybe, the long way round.
        if upwind_rad is not None and abs(e) > math.radians(20):
            through = wrap(upwind_rad - yaw_rad)
            if (0.0 < through < e) or (e < through < 0.0):
                e -= math.copysign(2.0 * math.pi, e)
        self.integral = max(-self.cap, min(self.cap, self.integral + e * dt_s))
        d = 0.0 if self.last_error is None else wrap(e - self.last_error) / dt_s
        self.last_error = e
        u = self.kp * e + self.ki * self.integral + self.kd * d
        # tacksim's rudder angle is positive for a turn to port (counter-clockwise).
        return max(-self.limit, min(self.limit, u))


def out_of_irons(bearing_rad, upwind_rad, no_go_rad=math.radians(45)):
    """A bearing closer to the wind than the no-go angle becomes the close-hauled heading on its side."""
    off = wrap(bearing_rad - upwind_rad)
    if abs(off) >= no_go_rad:
        return bearing_rad
    return wrap(upwind_rad + math.copysign(no_go_rad, off if off != 0.0 else 1.0))


def sheet_law(yaw_rad, upwind_rad, close_rad=math.radians(15), run_rad=math.radians(80)):
    """Sheet in close-hauled, out as the boat bears away: linear in the angle off the wind."""
    off = abs(wrap(yaw_rad - upwind_rad))
    f = max(0.0, min(1.0, (off - math.radians(45)) / math.radians(135)))
    return close_rad + f * (run_rad - close_rad)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", default="tcp://127.0.0.1:5555", help="the server's PUB endpoint (--bind)")
    ap.add_argument("--commands", default="tcp://127.0.0.1:5556", help="the server's PULL endpoint")
    ap.add_argument("--heading-deg", type=float, default=45.0, help="heading to hold, degrees CCW from pool +x")
    ap.add_argument("--waypoints", nargs="+", metavar="X,Y",
                    help="sail from waypoint to waypoint (m, pool frame), round and round, instead of one heading")
    ap.add_argument("--reach-m", type=float, default=0.6, help="a waypoint is reached this close")
    ap.add_argument("--upwind-deg", type=float, default=90.0, help="where the wind comes from")
    ap.add_argument("--rate-hz", type=float, default=10.0, help="the control loop's rate")
    ap.add_argument("--duration-s", type=float, default=20.0, help="wall time to run")
    ap.add_argument("--mode", choices=("servos", "heading"), default="servos",
                    help="send servo commands (PID here) or heading set-points (the boat's PID)")
    ap.add_argument("--stats", help="write the statistics as JSON to this file")
    a = ap.parse_args(argv)

    frames = remote.subscribe(a.frames)
    boat = remote.commander(a.commands)
    pid = HeadingPid()
    heading, upwind = math.radians(a.heading_deg), math.radians(a.upwind_deg)
    waypoints = [tuple(float(v) for v in w.split(",")) for w in a.waypoints or []]
    target = 0
    period = 1.0 / a.rate_hz
    arrivals, events, first, last = [], [], None, None
    pose = None
    start = time.monotonic()
    next_tick = start
    while time.monotonic() - start < a.duration_s:
        # take every message waiting until the next tick.
        while True:
            m = frames.recv(timeout_s=max(0.0, next_tick - time.monotonic()))
            if m is None:
                break
            topic, msg = m
            now = time.monotonic()
            if topic == "frame":
                arrivals.append(now)
                pose = msg["bodies"][0]
                last = (now, msg["t"])
                first = first or last
            elif topic == "event":
                events.append(msg["event"])
        next_tick += period
        if pose is None:
            continue
        yaw = yaw_of(pose)
        if waypoints:
            wx, wy = waypoints[target]
            if math.hypot(wx - pose["x"], wy - pose["y"]) < a.reach_m:
                target = (target + 1) % len(waypoints)
                wx, wy = waypoints[target]
            heading = out_of_irons(math.atan2(wy - pose["y"], wx - pose["x"]), upwind)
        if a.mode == "servos":
            boat.servos(pid.update(heading, yaw, period, upwind), sheet_law(yaw, upwind))
        else:
            boat.heading(heading)

    gaps = sorted(b - a_ for a_, b in zip(arrivals, arrivals[1:]))
    stats = {"frames": len(arrivals), "events": events}
    if gaps:
        stats["interval_mean_ms"] = 1000.0 * sum(gaps) / len(gaps)
        stats["interval_p99_ms"] = 1000.0 * gaps[min(len(gaps) - 1, int(0.99 * len(gaps)))]
        stats["interval_max_ms"] = 1000.0 * gaps[-1]
    if first and last and last[0] > first[0]:
        stats["sim_over_wall"] = (last[1] - first[1]) / (last[0] - first[0])
    print(json.dumps(stats))
    if a.stats:
        with open(a.stats, "w") as f:
            json.dump(stats, f)
    boat.close()
    frames.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
