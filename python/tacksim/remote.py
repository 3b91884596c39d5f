"""tacksim.remote: the client of `tacksim serve` (docs/live.md), for a controller in its own process.

Lock-step (the server waits for each request)::

    from tacksim import remote
    with remote.connect("tcp://127.0.0.1:5555") as s:
        s.reset(seed=0, overrides={"start.heading_deg": 45})
        r = s.step(heading=math.radians(45), duration_s=0.025)
        r["t"], r["pose"]["x"], r["sensed"], r["events"], r["done"]

Real time (the server runs on the wall clock): a Subscriber for its capture frames, events and
status, and a Commander that sends heading or servo commands, blower switches and resets::

    frames = remote.subscribe("tcp://127.0.0.1:5555")
    boat = remote.commander("tcp://127.0.0.1:5556")
    topic, msg = frames.recv()
    boat.heading(math.radians(45))

Only pyzmq (Debian's python3-zmq) and the standard library; messages are JSON objects of
protocol version 1.
"""

import json
import math

import zmq

PROTOCOL_VERSION = 1
POSE_KEYS = ("x", "y", "z", "roll", "pitch", "yaw")


class RemoteError(RuntimeError):
    """The server refused a request; the message says which field and why."""


def _message(kind, **fields):
    m = {"v": PROTOCOL_VERSION, "type": kind}
    m.update({k: v for k, v in fields.items() if v is not None})
    return json.dumps(m, allow_nan=False).encode()


def _angle(name, value):
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name}: {value!r} is not a finite number")
    return v


def _boat_command(heading, rudder, sheet, move):
    given = [heading is not None, rudder is not None or sheet is not None, move is not None]
    if sum(given) != 1:
        raise ValueError("give one of heading=, rudder= and sheet=, or move=")
    if given[1] and (rudder is None or sheet is None):
        raise ValueError("rudder= and sheet= come together")
    out = {}
    if heading is not None:
        out["heading_rad"] = _angle("heading", heading)
    if given[1]:
        out["rudder_rad"] = _angle("rudder", rudder)
        out["sheet_rad"] = _angle("sheet", sheet)
    if move is not None:
        out["move"] = move if isinstance(move, str) else ("left", "right", "up")[int(move)]
    return out


class _Socket:
    """One ZeroMQ socket connected to the server; closed by close() or at the end of a with."""

    def __init__(self, kind, endpoint, context=None, linger_ms=0):
        self.endpoint = endpoint
        self._socket = (context or zmq.Context.instance()).socket(kind)
        self._socket.setsockopt(zmq.LINGER, linger_ms)
        self._socket.connect(endpoint)

    def close(self):
        if self._socket is not None:
            self._socket.close()
            self._socket = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Session(_Socket):
    """A lock-step session (REQ socket). Every call waits at most `timeout_s` for the reply."""

    def __init__(self, endpoint, timeout_s=30.0, context=None):
        self.timeout_s = timeout_s
        self._context = context
        self._open(endpoint)

    def _open(self, endpoint):
        _Socket.__init__(self, zmq.REQ, endpoint, self._context)
        self._socket.setsockopt(zmq.RCVTIMEO, int(self.timeout_s * 1000))

    def request(self, raw):
        """Sends one message (bytes) and returns the reply as a dict; RemoteError for an error reply."""
        self._socket.send(raw)
        try:
            reply = self._socket.recv()
        except zmq.Again:
            # a REQ socket that lost its reply is stuck: a fresh one serves the next request.
            self.close()
            self._open(self.endpoint)
            raise TimeoutError(f"{self.endpoint}: no reply within {self.timeout_s} s") from None
        out = json.loads(reply)
        if out.get("type") == "error":
            raise RemoteError(out.get("error", "error"))
        return out

    def reset(self, seed=0, overrides=None, control="heading"):
        """A new episode: `overrides` as --set takes them ({key: value} or ["key=value"]), `control`
        "heading" (heading set-points and servo commands) or "maze" (maze moves)."""
        if isinstance(seed, bool) or int(seed) != seed:
            raise ValueError(f"seed: {seed!r} is not a whole number")
        return self.request(_message("reset", seed=int(seed), overrides=overrides, control=control))

    def step(self, heading=None, rudder=None, sheet=None, move=None, duration_s=None):
        """Sets the command, runs `duration_s` of sim time (a move without it: to the next decision)
        and returns the state: t, pose (x, y, z, roll, pitch, yaw as in trajectory.csv), velocity,
        sensed, servos, events, done, outcome (and maze with maze control)."""
        fields = _boat_command(heading, rudder, sheet, move)
        if duration_s is not None:
            fields["duration_s"] = float(duration_s)
        return self.request(_message("step", **fields))

    def blower(self, index, on=None, speed_mps=None):
        """Switches blower `index` on or off and/or sets its exit speed (m/s)."""
        return self.request(_message("blower", index=int(index), on=on, speed_mps=speed_mps))

    def info(self):
        """The scene's name and hash, rates, goal, obstacles and blowers."""
        return self.request(_message("info"))

    def close_server(self):
        """Asks the server to end (its files written) and closes this session."""
        out = self.request(_message("close"))
        self.close()
        return out


def connect(endpoint, timeout_s=30.0):
    """A lock-step session with `tacksim serve SCENE --lockstep --bind ENDPOINT`."""
    return Session(endpoint, timeout_s)


def pose_tuple(state):
    """The state's true pose as the tuple (x, y, z, roll, pitch, yaw)."""
    return tuple(state["pose"][k] for k in POSE_KEYS)


class Subscriber(_Socket):
    """Real time's published messages: ("frame" | "event" | "status", dict)."""

    def __init__(self, endpoint, topics=("frame", "event", "status"), context=None):
        super().__init__(zmq.SUB, endpoint, context)
        for t in topics:
            self._socket.setsockopt(zmq.SUBSCRIBE, t.encode())

    def recv(self, timeout_s=None):
        """The next message as (topic, dict); None after `timeout_s` without one."""
        if timeout_s is not None and not self._socket.poll(int(timeout_s * 1000)):
            return None
        topic, body = self._socket.recv_multipart()
        return topic.decode(), json.loads(body)


class Commander(_Socket):
    """Real time's commands (PUSH): taken by the server whenever they arrive. Closing waits up to a
    second for what was sent to leave."""

    def __init__(self, endpoint, context=None):
        super().__init__(zmq.PUSH, endpoint, context, linger_ms=1000)

    def send_raw(self, raw):
        self._socket.send(raw)

    def heading(self, heading_rad):
        """A heading set-point for the PID, rad CCW from pool +x."""
        self._socket.send(_message("command", **_boat_command(heading_rad, None, None, None)))

    def servos(self, rudder_rad, sheet_rad):
        """Rudder and sheet servo commands, rad, applied after the link's latency."""
        self._socket.send(_message("command", **_boat_command(None, rudder_rad, sheet_rad, None)))

    def blower(self, index, on=None, speed_mps=None):
        self._socket.send(_message("blower", index=int(index), on=on, speed_mps=speed_mps))

    def reset(self, seed=0, overrides=None):
        self._socket.send(_message("reset", seed=int(seed), overrides=overrides))


def subscribe(endpoint, topics=("frame", "event", "status")):
    """A Subscriber of `tacksim serve SCENE --realtime --bind ENDPOINT`."""
    return Subscriber(endpoint, topics)


def commander(endpoint):
    """A Commander for the server's --commands-bind endpoint (--bind's port + 1 by default)."""
    return Commander(endpoint)
