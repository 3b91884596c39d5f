#!/usr/bin/python3
"""Writes examples/data/: small motion-capture takes, servo logs, transforms and a campaign
manifest, made from tacksim's own runs, so that the commands in README.md and docs/ run as
written on a fresh clone (the testbed's real logs are not in the repository).

    /usr/bin/python3 tools/make_sample_data.py [--tacksim build/cli/tacksim] [--out examples/data]

Two runs of scenario 3 (scenes/scenario3_c2f.yaml, the scene's own trained table, 20 s each,
seeds 7 and 8) are exported as a capture system would have recorded them:

- take_007.csv: an OptiTrack Motive 1.23 CSV export of run 7 at 40 Hz, Y up, millimetres,
  quaternions; a static calibration wand first, then the boat; the capture's ground axes turned
  30 degrees from the pool's, its origin at pool (4, 5) m; 1 mm of marker jitter; two short
  occlusions (empty cells). mocap.yaml is its capture-to-pool transform.
- take_008_vicon.csv: a Vicon Nexus CSV export of run 8 at 40 Hz, Z up, millimetres, XYZ Euler
  degrees, the object "sailboat:hull"; vicon.yaml is its transform.
- servo_007.csv, servo_008.csv: each run's rudder and sheet commands (radians) on the boat's own
  clock, which runs 100 s behind the capture's (--commands-offset-s 100).
- campaign.yaml: a tacksim validate manifest replaying both takes from their servo logs.

Only the standard library; the output is the same bytes every time (the runs are deterministic,
the jitter is seeded).
"""

import argparse
import csv
import math
import os
import random
import subprocess
import sys
import tempfile

SCENE = "scenes/scenario3_c2f.yaml"
DURATION_S = 20
CLOCK_OFFSET_S = 100.0  # the servo log's clock runs this far behind the capture's
MARKER_HEIGHT_M = 0.35  # the rigid body's origin above the hull's reference point
MOTIVE_ROTATION_DEG, MOTIVE_OFFSET_M = 30.0, (4.0, 5.0)
VICON_ROTATION_DEG, VICON_OFFSET_M = -90.0, (0.5, 9.5)


def run(tacksim, seed, out):
    subprocess.run([tacksim, "run", SCENE, "--seed", str(seed), "--duration-s", str(DURATION_S), "--out", out],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(out, "trajectory.csv"), newline="") as f:
        return list(csv.DictReader(f))


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def rot(axis, angle):
    c, s = math.cos(angle), math.sin(angle)
    if axis == "x":
        return [[1, 0, 0], [0, c, -s], [0, s, c]]
    if axis == "y":
        return [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    return [[c, -s, 0], [s, c, 0], [0, 0, 1]]


def ground_pose(row, rotation_deg, offset_m):
    """The body's position (m) and attitude in the capture's ground frame (z up), whose axes are
    turned rotation_deg from the pool's and whose origin is at offset_m in the pool."""
    a = -math.radians(rotation_deg)
    px, py = float(row["x"]) - offset_m[0], float(row["y"]) - offset_m[1]
    p = (math.cos(a) * px - math.sin(a) * py, math.sin(a) * px + math.cos(a) * py, float(row["z"]) + MARKER_HEIGHT_M)
    yaw = float(row["yaw"]) + a
    r = matmul(matmul(rot("z", yaw), rot("y", float(row["pitch"]))), rot("x", float(row["roll"])))
    return p, r


def quaternion(r):
    """(x, y, z, w) of a rotation matrix (Shepperd's method)."""
    t = r[0][0] + r[1][1] + r[2][2]
    if t > 0:
        s = 2 * math.sqrt(1 + t)
        return ((r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s, s / 4)
    i = max(range(3), key=lambda k: r[k][k])
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2 * math.sqrt(1 + r[i][i] - r[j][j] - r[k][k])
    q = [0.0, 0.0, 0.0]
    q[i], q[j], q[k] = s / 4, (r[j][i] + r[i][j]) / s, (r[k][i] + r[i][k]) / s
    return (q[0], q[1], q[2], (r[k][j] - r[j][k]) / s)


def fixed(v, digits):
    """v with `digits` decimals, never '-0.000'."""
    text = f"{v:.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0 else text


def occluded(i, bursts):
    return any(b <= i < b + n for b, n in bursts)


def write_motive(rows, path, rng):
    # Motive's frame: Y up; the ground axes are X and -Z (pool x = X, pool y = -Z).
    m = [[1, 0, 0], [0, 0, 1], [0, -1, 0]]  # ground (x, y, z) -> capture (X, Y, Z)
    mt = [list(c) for c in zip(*m)]
    with open(path, "w", newline="") as f:
        f.write("Format Version,1.23,Take Name,take_007,Capture Frame Rate,40,Export Frame Rate,40,"
                "Rotation Type,Quaternion,Length Units,Millimeters,Coordinate Space,Global\n\n")
        f.write(",Type" + ",Rigid Body" * 14 + "\n")
        f.write(",Name" + ",wand" * 7 + ",boat" * 7 + "\n")
        f.write(",ID" + ",1" * 7 + ",2" * 7 + "\n")
        f.write("," + (",Rotation" * 4 + ",Position" * 3) * 2 + "\n")
        f.write("Frame,Time (Seconds)" + ",X,Y,Z,W,X,Y,Z" * 2 + "\n")
        for i, row in enumerate(rows):
            wand = "0.000000,0.000000,0.000000,1.000000,-850.000,12.500,3150.000"
            if occluded(i, [(211, 4), (530, 9)]):
                boat = ",,,,,,"
            else:
                p, r = ground_pose(row, MOTIVE_ROTATION_DEG, MOTIVE_OFFSET_M)
                q = quaternion(matmul(matmul(m, r), mt))
                c = [1000 * v + rng.gauss(0, 1) for v in (p[0], p[2], -p[1])]
                boat = ",".join(fixed(v, 6) for v in q) + "," + ",".join(fixed(v, 3) for v in c)
            f.write(f"{i},{float(row['t']):.6f},{wand},{boat}\n")


def write_vicon(rows, path, rng):
    with open(path, "w", newline="") as f:
        f.write("Objects\n40\n,,sailboat:hull,,,,,\nFrame,Sub Frame,RX,RY,RZ,TX,TY,TZ\n,,deg,deg,deg,mm,mm,mm\n")
        for i, row in enumerate(rows):
            if occluded(i, [(402, 6)]):
                f.write(f"{i + 1},0,,,,,,\n")
                continue
            p, r = ground_pose(row, VICON_ROTATION_DEG, VICON_OFFSET_M)
            # Vicon's RX, RY, RZ as tacksim reads them: R = Rx(RX) Ry(RY) Rz(RZ)
            ry = math.asin(max(-1.0, min(1.0, r[0][2])))
            rx, rz = math.atan2(-r[1][2], r[2][2]), math.atan2(-r[0][1], r[0][0])
            angles = ",".join(fixed(math.degrees(v), 4) for v in (rx, ry, rz))
            pos = ",".join(fixed(1000 * v + rng.gauss(0, 1), 3) for v in p)
            f.write(f"{i + 1},0,{angles},{pos}\n")


def write_servo(rows, path):
    with open(path, "w", newline="") as f:
        f.write("t,rudder,sheet\n")
        for row in rows:
            f.write(f"{float(row['t']) - CLOCK_OFFSET_S:.3f},{fixed(float(row['rudder']), 6)},{fixed(float(row['sheet']), 6)}\n")


def write_text(path, text):
    with open(path, "w") as f:
        f.write(text)


TRANSFORM = """# {what}: the capture-to-pool transform (the keys of a scene's capture: section,
# docs/sim-to-real.md). Written by tools/make_sample_data.py.
up: {up}
body: {body}
rotation_deg: {rotation:g}   # the capture's ground axes turned by this about up onto the pool's
offset_m: [{ox:g}, {oy:g}]  # the pool position of the capture's origin
"""

CAMPAIGN = """# A validation campaign over the sample takes (tacksim validate examples/data/campaign.yaml
# --out DIR). Paths are relative to this file. Written by tools/make_sample_data.py.
defaults: {{scene: ../../{scene}, commands_offset_s: {offset:g}}}
runs:
  - {{name: take_007, real: take_007.csv, transform: mocap.yaml, commands: servo_007.csv, seed: 7}}
  - {{name: take_008, real: take_008_vicon.csv, transform: vicon.yaml, commands: servo_008.csv, seed: 8}}
  - {{name: take_007_other_gusts, real: take_007.csv, transform: mocap.yaml, commands: servo_007.csv, seed: 1}}
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tacksim", default="build/cli/tacksim", help="the tacksim executable")
    ap.add_argument("--out", default="examples/data", help="the folder to write (made if missing)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        r7 = run(a.tacksim, 7, os.path.join(tmp, "r7"))
        r8 = run(a.tacksim, 8, os.path.join(tmp, "r8"))
    write_motive(r7, os.path.join(a.out, "take_007.csv"), random.Random(7))
    write_vicon(r8, os.path.join(a.out, "take_008_vicon.csv"), random.Random(8))
    write_servo(r7, os.path.join(a.out, "servo_007.csv"))
    write_servo(r8, os.path.join(a.out, "servo_008.csv"))
    write_text(os.path.join(a.out, "mocap.yaml"),
               TRANSFORM.format(what="take_007.csv (Motive)", up="y", body="boat", rotation=MOTIVE_ROTATION_DEG,
                                ox=MOTIVE_OFFSET_M[0], oy=MOTIVE_OFFSET_M[1]))
    write_text(os.path.join(a.out, "vicon.yaml"),
               TRANSFORM.format(what="take_008_vicon.csv (Vicon)", up="z", body="sailboat", rotation=VICON_ROTATION_DEG,
                                ox=VICON_OFFSET_M[0], oy=VICON_OFFSET_M[1]))
    write_text(os.path.join(a.out, "campaign.yaml"), CAMPAIGN.format(scene=SCENE, offset=CLOCK_OFFSET_S))
    print(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
