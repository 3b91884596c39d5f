#!/usr/bin/python3
"""examples/data/ is what tools/make_sample_data.py writes with this build: the sample takes are
the simulator's own runs, and stay so when the physics changes (regenerate them then:
`/usr/bin/python3 tools/make_sample_data.py`).

    sample_data_test.py --source DIR --tacksim PATH
"""

import argparse
import filecmp
import subprocess
import sys
import tempfile
from pathlib import Path


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--source", type=Path, required=True)
    ap.add_argument("--tacksim", type=Path, required=True)
    a = ap.parse_args()
    committed = a.source / "examples" / "data"
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(["/usr/bin/python3", str(a.source / "tools" / "make_sample_data.py"), "--tacksim",
                        str(a.tacksim), "--out", tmp], cwd=a.source, check=True, stdout=subprocess.DEVNULL)
        written = sorted(p.name for p in Path(tmp).iterdir())
        if len(written) < 7:
            print(f"the generator wrote only {written}")
            return 1
        stale = [n for n in written if not (committed / n).exists() or not filecmp.cmp(Path(tmp) / n, committed / n,
                                                                                       shallow=False)]
        if stale:
            print("examples/data/ is not what tools/make_sample_data.py writes now: " + ", ".join(stale) +
                  "\nregenerate: /usr/bin/python3 tools/make_sample_data.py")
            return 1
        print(f"examples/data/: {len(written)} files, each what the generator writes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
