"""tacksim.remote against `tacksim serve` in its own process: lock-step runs equal tacksim hold's
and tacksim run's to the bit; real time's frames, fail-safe and a second client; bad input."""

import json
import math
import os
import random
import signal
import subprocess
import sys
import time

import pytest

import tacksim
from tacksim import remote
from conftest import BINARY, SOURCE, TESTBED, last_row, tacksim_cli

SCENARIO3 = os.path.join(SOURCE, "scenes", "scenario3_c2f.yaml")
LIVE_CLIENT = os.environ.get("TACKSIM_LIVE_CLIENT", os.path.join(SOURCE, "build", "examples", "live_client"))
CONTROLLER = os.path.join(SOURCE, "examples", "live_controller.py")


class Server:
    """`tacksim serve` on free loopback ports; its endpoints from its first line."""

    def __init__(self, scene, *flags):
        self.proc = subprocess.Popen([BINARY, "serve", scene, *flags, "--bind", "tcp://127.0.0.1:*",
                                      *(["--commands-bind", "tcp://127.0.0.1:*"] if "--realtime" in flags else [])],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.proc.stdout.readline().split()
        assert line, self.proc.stderr.read()
        self.endpoints = line[1:]

    def stop(self):
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        out, err = self.proc.communicate(timeout=30)
        return self.proc.returncode, err

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.communicate()


def pose_of_row(row):
    return tuple(float(row[k]) for k in remote.POSE_KEYS)


def test_a_heading_held_over_the_socket_ends_where_tacksim_hold_ends_bit_for_bit(tmp_path):
    with Server(TESTBED, "--lockstep") as server, remote.connect(server.endpoints[0]) as s:
        st = s.reset(seed=0, overrides={"start.heading_deg": 45, "episode.timeout_s": 60})
        assert st["type"] == "reset" and st["t"] == 0.0
        while not st["done"]:
            st = s.step(heading=math.radians(45), duration_s=0.025)
        # the C++ client, a process of its own, gets the same bits.
        cpp = subprocess.run([LIVE_CLIENT, server.endpoints[0], "45", "60", "0"], capture_output=True, text=True,
                             check=True).stdout.split()
        s.close_server()
    tacksim_cli("hold", TESTBED, "--heading-deg", "45", "--duration-s", "60", "--seed", "0", "--out", str(tmp_path))
    row = last_row(tmp_path / "trajectory.csv")
    assert st["t"] == float(row["t"]) and st["outcome"] == "wall"  # the wall comes before 60 s
    assert remote.pose_tuple(st) == pose_of_row(row)
    assert [float(v) for v in cpp[2:]] == list(pose_of_row(row)) and cpp[1] == "wall"


def test_scenario3s_table_sailed_move_by_move_ends_where_tacksim_run_ends(tmp_path):
    policy = tacksim.train(tacksim.load_scene(SCENARIO3))
    with Server(SCENARIO3, "--lockstep") as server, remote.connect(server.endpoints[0]) as s:
        for seed in (0, 7):
            st = s.reset(seed=seed, control="maze")
            moves = 0
            while not st["done"]:
                m = st["maze"]
                move = policy.greedy(m["fine"], m["col"], m["row"], m["counter"])
                assert m["allowed"][move]
                st = s.step(move=move)
                moves += 1
            out = tmp_path / f"run{seed}"
            tacksim_cli("run", SCENARIO3, "--seed", str(seed), "--out", str(out))
            row = last_row(out / "trajectory.csv")
            assert remote.pose_tuple(st) == pose_of_row(row) and st["t"] == float(row["t"])
            assert st["outcome"] == json.load(open(out / "summary.json"))["outcome"]
            assert moves > 5


def test_the_session_files_are_written_as_tacksim_run_writes_them(tmp_path):
    out = tmp_path / "served"
    with Server(TESTBED, "--lockstep", "--out", str(out)) as server, remote.connect(server.endpoints[0]) as s:
        s.reset(seed=2)
        for k in range(40):
            s.step(rudder=0.2, sheet=0.4, duration_s=0.1)
        s.blower(0, on=False)
        s.step(heading=1.0, duration_s=1.0)
        code, err = server.stop()  # SIGTERM: the session ends and writes its files
    assert code == 0, err
    ep = out / "episode-001"
    summary = json.load(open(ep / "summary.json"))
    assert summary["served"] == "lockstep" and summary["seed"] == 2 and summary["commands_received"] == 42
    assert last_row(ep / "trajectory.csv")["t"] == "5"
    commands = open(ep / "commands.csv").read().splitlines()
    assert commands[0] == "wall_s,t,command,a,b" and commands[1].split(",")[1:] == ["0", "servos", "0.2", "0.4"]
    assert commands[-2].split(",")[2:4] == ["blower", "0"] and commands[-1].split(",")[2] == "heading"
    assert not os.path.exists(out / "episode-000")  # the first episode never stepped


def test_bad_requests_get_error_replies_and_the_server_goes_on():
    rng = random.Random(5)
    with Server(TESTBED, "--lockstep") as server, remote.connect(server.endpoints[0]) as s:
        for _ in range(500):
            raw = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 80)))
            with pytest.raises(remote.RemoteError):
                s.request(raw)
        with pytest.raises(remote.RemoteError, match="duration_s: 0.001 is not a whole number of physics steps"):
            s.step(heading=1.0, duration_s=0.001)
        with pytest.raises(remote.RemoteError, match="pool.width_m"):
            s.reset(overrides={"pool.width_m": -1})
        with pytest.raises(remote.RemoteError, match="move: this episode has heading control"):
            s.step(move="up")
        with pytest.raises(ValueError, match="give one of"):
            s.step(duration_s=1.0)
        with pytest.raises(ValueError, match="not a finite number"):
            s.step(heading=math.nan, duration_s=1.0)
        assert s.step(heading=1.0, duration_s=0.5)["t"] == 0.5


def refused(*args):
    """The command's exit status and stderr; a server that serves instead is a failure, not a hang."""
    try:
        p = subprocess.run([BINARY, *args], capture_output=True, text=True, timeout=20)
    except subprocess.TimeoutExpired:
        pytest.fail(f"tacksim {' '.join(args)} served instead of refusing")
    return p.returncode, p.stderr


def test_an_address_other_than_loopback_needs_a_flag():
    code, err = refused("serve", TESTBED, "--lockstep", "--bind", "tcp://0.0.0.0:5999")
    assert code == 2 and "--bind tcp://0.0.0.0:5999: not a loopback address" in err
    code, err = refused("serve", TESTBED, "--bind", "tcp://127.0.0.1:5999")
    assert code == 2 and "give --lockstep or --realtime" in err


def test_real_time_frames_come_at_the_capture_rate_and_a_silent_controller_fails_safe(tmp_path):
    out = tmp_path / "rt"
    with Server(TESTBED, "--realtime", "--silence-s", "0.5", "--out", str(out)) as server:
        frames, commands = server.endpoints
        sub = remote.subscribe(frames)
        # the example controller, a process of its own, drives for 2 s and is killed.
        ctl = subprocess.Popen([sys.executable, CONTROLLER, "--frames", frames, "--commands", commands,
                                "--duration-s", "30"], stdout=subprocess.PIPE, text=True,
                               env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
        got, events, t_kill, taken_over = [], [], None, False
        start = time.monotonic()
        while time.monotonic() - start < 6.0:
            m = sub.recv(timeout_s=1.0)
            assert m is not None, "the server fell silent"
            topic, msg = m
            if topic == "frame":
                got.append((time.monotonic(), msg))
            elif topic == "event":
                events.append((time.monotonic(), msg["event"]))
                if msg["event"] == "failsafe" and t_kill is not None and not taken_over:
                    # a new client takes over the same session.
                    remote.commander(commands).heading(math.radians(60))
                    taken_over = True
            if t_kill is None and time.monotonic() - start > 2.5:
                ctl.kill()
                ctl.wait()
                t_kill = time.monotonic()
        code, err = server.stop()
    assert code == 0, err
    after = [(t, e) for t, e in events if t > t_kill]
    assert [e for _, e in after[:2]] == ["failsafe", "resumed"], events
    # within the stated silence of the last command (sent at 10 Hz until the kill), and some slack
    # for a loaded machine's delivery.
    assert after[0][0] - t_kill < 0.5 + 0.4
    nominal = 1.0 / 120.0
    ts = [msg["t"] for _, msg in got]
    assert all(abs(b - a - nominal) < 1e-9 for a, b in zip(ts, ts[1:]))  # every sample, in order
    assert [msg["frame"] for _, msg in got] == list(range(got[0][1]["frame"], got[0][1]["frame"] + len(got)))
    summary = json.load(open(out / "episode-000" / "summary.json"))
    assert summary["served"] == "realtime" and summary["commands_received"] > 10
    kinds = [r.split(",")[2] for r in open(out / "episode-000" / "commands.csv").read().splitlines()[1:]]
    assert kinds.count("failsafe") >= 1 and kinds[-1] in ("heading", "failsafe")


def test_a_lockstep_server_ends_after_its_duration_without_a_client():
    start = time.monotonic()
    p = subprocess.run([BINARY, "serve", TESTBED, "--lockstep", "--bind", "tcp://127.0.0.1:*", "--duration-s", "1"],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    assert 1.0 <= time.monotonic() - start < 30 and "serve: 1 episodes, 0 commands" in p.stderr
