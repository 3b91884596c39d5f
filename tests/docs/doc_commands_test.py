#!/usr/bin/python3
"""Every command in README.md, docs/*.md and examples/**/*.md runs as written, from a fresh copy
of the repository after the main command (issue 19: "runnable docs").

A command is a line of an indented code block that starts with `tacksim`, `build/cli/tacksim`,
`mpirun`, `bash` or `/usr/bin/python3` (after an optional `$ ` prompt; `\\` continues it), or an
inline code span that starts with `tacksim` and names a path. A span or line with a placeholder
(an upper-case word such as SCENE, LOG or F.png, `…`, `...` or an optional `[PART]`) is a
synopsis, not a command. Each documentation file runs in document order in its own copy of the
tree, made after `bash scripts/demo.sh --no-build` (the main job on this build), with `build/`
this build and `build/cli` on the PATH, as README.md says; `../shared` is the real folder when
it exists, and a command that reads it is skipped (and said so) when it does not; the docs'
`real-logs/` (what tools/import_lab_logs.py makes of the lab's workbooks) is `../shared/real-logs`.

What the test changes, so that the suite stays within minutes (printed for every command changed):
  --seeds N       at most 10 seeds      --max-evals N    at most 2     --cv-max-evals N   1
  fit                                   no objective profiles (--profile-points 0)
  inertia_delay.sh SEEDS                at most 10 (the script's default is 200)
  run --video / --frames                the first 10 s of the run (--duration-s 10)
  ${SLURM_ARRAY_TASK_ID} ... /K         run once for each task 1..K, as the job array would
  mpirun                                as root and oversubscribed (Open MPI's environment)
  q_learning_in_physics.py              --episodes 64 --eval-seeds 10 (its defaults: 4000, 200)
  bench_python.py                       one short round (--rounds 1 --steps 200 --vec-steps 10 --batch-seeds 8)
  deep_baseline.py                      the suite's first scene, --steps 1500 --eval-seeds 8 (its defaults: every
                                        scene, 200000, 1000)
Python commands run with PYTHONPATH=build/python, as docs/python.md says; those that use the module
are not run when the build has none (the sanitizer build).
Not run: `bash scripts/demo.sh` (run first, with --no-build), `bash scripts/test.sh` (the suite
that runs this test), `bash scripts/fuzz.sh` (which it runs after the suite; 1800: two hours) and
`bash scripts/mutate.sh` (a build and a suite run per mutant).

    doc_commands_test.py --source DIR --build DIR [--with-mpi] [--keep]
"""

import argparse
import concurrent.futures
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

STARTS = ("tacksim ", "build/cli/tacksim ", "mpirun ", "bash ", "/usr/bin/python3 ")
NOT_RUN = {
    "bash scripts/demo.sh": "the main command: run first, on this build (--no-build)",
    "bash scripts/test.sh": "the test suite, which runs this test",
    "bash scripts/test.sh --sanitize": "the test suite, which runs this test",
    "bash scripts/fuzz.sh": "the fuzz run, which the test command runs after the suite",
    "bash scripts/fuzz.sh 1800": "the fuzz campaign: two hours",
    "bash scripts/mutate.sh": "the mutation check: a build and a suite run per mutant, about 18 minutes",
    "/usr/bin/python3 tools/import_lab_logs.py ../spk/Experiment/data/0712*.xlsx ../spk/HostControl/0712*.xlsx "
    "../spk/HostControl/20190712*.xlsx --out real-logs":
        "needs the lab's workbooks from GitHub; its test converts workbooks made in their layout",
    "bash scripts/mutate.sh 'fit|window'": "the mutation check of some mutants: a build of its own",
}
# (out/deep/ is what deep_baseline.py writes: a command that reads it needs the module too)
USES_MODULE = ("import tacksim", "q_learning_in_physics.py", "bench_python.py", "live_lockstep.py",
               "live_controller.py", "deep_baseline.py", "out/deep/")
PLACEHOLDER = re.compile(r"(^|[\s=(\[])[A-Z][A-Z0-9_]*([./=:\]\s]|$)|…|\.\.\.(?!\w)|\[[A-Z-]")
TREE = ("scenes", "examples", "tools", "benchmarks", "scripts", "docs")


def block_commands(path):
    """(line, command) for every command line of the file's indented code blocks."""
    lines = path.read_text().split("\n")
    out, i, in_block, prev_blank = [], 0, False, True
    while i < len(lines):
        line = lines[i]
        if line.startswith("    ") and (in_block or prev_blank):
            in_block = True
            s = line[4:]
            if s.startswith("$ "):
                s = s[2:]
            if s.startswith(STARTS):
                first = i
                while s.endswith("\\") and i + 1 < len(lines):
                    i += 1
                    s = s[:-1].rstrip() + " " + lines[i].strip()
                out.append((first + 1, s))
        elif line.strip():
            in_block = False
        prev_blank = not line.strip()
        i += 1
    return out


def inline_commands(path):
    """(line, command) for every inline `tacksim ...` span that names a path."""
    text = path.read_text()
    out = []
    for m in re.finditer(r"`(tacksim [^`]*)`", text):
        s = " ".join(m.group(1).split())
        if any("/" in tok for tok in s.split()[1:]):
            out.append((text[: m.start()].count("\n") + 1, s))
    return out


def commands(path):
    found = sorted(block_commands(path) + inline_commands(path))
    return [(n, c) for n, c in found if not PLACEHOLDER.search(c.split(" #")[0])]


def cap(cmd, flag, most):
    return re.sub(rf"((?<![\w-]){re.escape(flag)}\s+)(\d+)", lambda m: m.group(1) + str(min(int(m.group(2)), most)), cmd)


def shortened(cmd):
    c = cap(cap(cap(cmd, "--seeds", 10), "--max-evals", 2), "--cv-max-evals", 1)
    if re.search(r"tacksim\s+fit\s", c) and "--profile-points" not in c:
        c = c.split(" #")[0].rstrip() + " --profile-points 0"
    if re.search(r"tacksim\s+run\s", c) and re.search(r"\s--(video|frames)\s", c) and "--duration-s" not in c:
        c = c.split(" #")[0].rstrip() + " --duration-s 10"
    if "q_learning_in_physics.py" in c and "--episodes" not in c:
        c = c.split(" #")[0].rstrip() + " --episodes 64 --eval-seeds 10"
    if "deep_baseline.py" in c:
        c = re.sub(r"\s--(steps|eval-seeds)\s+\d+", "", c.split(" #")[0].rstrip()) + \
            " scenes/suite/1_scenario3.yaml --steps 1500 --eval-seeds 8"
    if "bench_python.py" in c:
        c = re.sub(r"\s--rounds\s+\d+", "", c.split(" #")[0].rstrip()) + \
            " --rounds 1 --steps 200 --vec-steps 10 --batch-seeds 8"
    m = re.search(r"inertia_delay\.sh(\s+(\d+))?", c)
    if m:
        seeds = min(int(m.group(2)), 10) if m.group(2) else 10
        c = c[: m.start()] + f"inertia_delay.sh {seeds}" + c[m.end():]
    return c


def expanded(cmd):
    """The command as the shell runs it: one per array task for a job-array line."""
    m = re.search(r"\$\{SLURM_ARRAY_TASK_ID\}/(\d+)", cmd)
    if not m:
        return [("", cmd)]
    return [(f"export SLURM_ARRAY_TASK_ID={k}\n", cmd) for k in range(1, int(m.group(1)) + 1)]


def run(cmd, cwd, env, timeout=300):
    t0 = time.monotonic()
    p = subprocess.run(["bash", "-c", "set -o pipefail\n" + cmd], cwd=cwd, env=env, capture_output=True, text=True,
                       timeout=timeout)
    return p, time.monotonic() - t0


def make_tree(source, build, root):
    repo = root / "tacksim"
    repo.mkdir(parents=True)
    for d in TREE:
        shutil.copytree(source / d, repo / d, ignore=shutil.ignore_patterns("__pycache__"))
    for f in ("README.md",):
        shutil.copy(source / f, repo / f)
    (repo / "build").symlink_to(build.resolve())
    shared = source.resolve().parent / "shared"
    if shared.is_dir():
        (root / "shared").symlink_to(shared.resolve())
        # the docs' real-logs/, which a user makes with tools/import_lab_logs.py: the same logs.
        if (shared / "real-logs").is_dir():
            (repo / "real-logs").symlink_to((shared / "real-logs").resolve())
    return repo


def run_doc(doc, cmds, source, root, main_tree, env, with_mpi, no_module):
    """Runs one file's commands in order in its own copy of the tree: (log lines, failures, not run)."""
    log, failures, skipped = [], [], []
    tree = root / "-".join(doc.relative_to(source).with_suffix("").parts) / "tacksim"
    shutil.copytree(main_tree, tree, symlinks=True)
    if (main_tree.parent / "shared").exists():
        (tree.parent / "shared").symlink_to((main_tree.parent / "shared").resolve())
    env = dict(env, PATH=f"{tree / 'build' / 'cli'}:{os.environ.get('PATH', '')}",
               PYTHONPATH=str(tree / "build" / "python"), PYTHONDONTWRITEBYTECODE="1")
    # a sanitized build's module needs the sanitizers preloaded into the interpreter: not run here.
    has_module = (tree / "build" / "python" / "tacksim").is_dir() and not no_module
    for line, cmd in cmds:
        where = f"{doc.relative_to(source)}:{line}"
        why = NOT_RUN.get(cmd.split(" #")[0].strip())
        if why is None and "../shared" in cmd and not (tree.parent / "shared").exists():
            why = "no ../shared here"
        if why is None and re.search(r"(^|\s)real-logs/", cmd) and not (tree / "real-logs").exists():
            why = "no real-logs/ here (tools/import_lab_logs.py makes it)"
        if why is None and any(u in cmd for u in USES_MODULE) and not has_module:
            why = "built without the Python module"
        if why is None and cmd.startswith("mpirun") and not (with_mpi and shutil.which("mpirun")):
            why = "built without MPI, or no mpirun"
        if why:
            skipped.append(f"{where}: {cmd} ({why})")
            continue
        short = shortened(cmd)
        cmd_env = env
        if cmd.startswith("mpirun"):  # Open MPI's own allocations are not ours to report
            cmd_env = dict(env, ASAN_OPTIONS=":".join(
                o for o in (env.get("ASAN_OPTIONS"), "detect_leaks=0") if o))
        for prefix, c in expanded(short):
            p, dt = run(prefix + c, tree, cmd_env)
            note = "" if short == cmd else f"  [shortened: {short}]"
            task = prefix.strip().replace("export ", "") + " " if prefix else ""
            log.append(f"{'ok  ' if p.returncode == 0 else 'FAIL'} {dt:6.1f} s  {where}: {task}{cmd}{note}")
            if p.returncode != 0:
                failures.append(f"{where}: {task}{c}\n  exit {p.returncode}\n" +
                                "\n".join("  | " + t for t in (p.stdout + p.stderr).splitlines()[-15:]))
    return log, failures, skipped


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--source", type=Path, required=True)
    ap.add_argument("--build", type=Path, required=True)
    ap.add_argument("--with-mpi", action="store_true", help="the build has MPI: run the mpirun lines")
    ap.add_argument("--keep", action="store_true", help="keep the trees (printed) for a look")
    ap.add_argument("--no-module", action="store_true",
                    help="run no command that imports tacksim (the sanitized build's module)")
    a = ap.parse_args()
    docs = [a.source / "README.md"] + sorted((a.source / "docs").glob("*.md")) + \
        sorted((a.source / "examples").glob("**/*.md"))
    found = {doc: commands(doc) for doc in docs}
    total = sum(len(c) for c in found.values())
    root = Path(tempfile.mkdtemp(prefix="tacksim-docs-"))
    try:
        main_tree = make_tree(a.source, a.build, root / "main")
        env = dict(os.environ, PATH=f"{main_tree / 'build' / 'cli'}:{os.environ.get('PATH', '')}",
                   OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
                   OMPI_MCA_rmaps_base_oversubscribe="1")
        p, dt = run("bash scripts/demo.sh --no-build", main_tree, env, timeout=600)
        print(f"main command: bash scripts/demo.sh --no-build ({dt:.1f} s)", flush=True)
        if p.returncode != 0:
            print(p.stdout + p.stderr)
            return 1
        # the files are independent (each its own tree): two at a time, the order of each kept.
        with concurrent.futures.ThreadPoolExecutor(max_workers=min(2, os.cpu_count() or 1)) as pool:
            jobs = [pool.submit(run_doc, doc, cmds, a.source, root, main_tree, env, a.with_mpi, a.no_module)
                    for doc, cmds in found.items() if cmds]
            results = [j.result() for j in jobs]
        failures = [f for r in results for f in r[1]]
        skipped = [s for r in results for s in r[2]]
        for log, _, _ in results:
            print("\n".join(log))
        for s in skipped:
            print("not run  " + s)
        print(f"{sum(len(r[0]) for r in results)} runs, {len(failures)} failed, {len(skipped)} commands not run, "
              f"of {total} found")
        # the extraction itself must find the docs' commands: a format change that hid them all
        # would otherwise pass.
        if total < 40:
            failures.append(f"only {total} documented commands found: has the docs' command format changed?")
        for f in failures:
            print("\n" + f)
        return 1 if failures else 0
    finally:
        if a.keep:
            print(f"trees kept in {root}")
        else:
            shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
