#!/usr/bin/env bash
# The mutation check (issue 33): every mutant of tests/mutants/*.mutants (a hand-made, realistic
# bug: file, text, replacement, the tests expected to kill it) applied alone to a copy of the tree,
# rebuilt (Release without LTO, in build-mutate/), and run against its expected tests; when they
# all pass, against the whole suite but the documented-commands test. Prints killed or survived
# for each, with the test that caught it and the time, then the counts; exits 1 when a mutant
# survived, is stale (its text is not in the file exactly once) or does not build.
#   bash scripts/mutate.sh [NAME_REGEX]      # only the mutants whose name matches
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
work=${MUTATE_DIR:-build-mutate}
src="$work/src" build="$work/build"
# the tree as it is now, tracked and new files alike (not ignored ones); tar keeps the times, so
# that a second run rebuilds only what changed.
rm -rf "$src"
mkdir -p "$src" "$build"
git ls-files -z --cached --others --exclude-standard | tar --null -T - -cf - | tar -xf - -C "$src"
# a file whose content differs from the last copy's gets a new time: its kept time can be older
# than objects the last run built (a mutant rebuilds its dependents), which would then be taken
# as up to date with a header they were not compiled against.
(cd "$src" && find . -type f -print0 | LC_ALL=C sort -z | xargs -0 sha256sum) > "$work/src.sha256.new"
if [ -f "$work/src.sha256" ]; then
  LC_ALL=C comm -13 <(LC_ALL=C sort "$work/src.sha256") <(LC_ALL=C sort "$work/src.sha256.new") | cut -c67- |
    (cd "$src" && while IFS= read -r f; do touch -- "$f"; done)
else
  find "$build" -name '*.o' -delete 2>/dev/null || true  # no record of what was built from what
fi
mv "$work/src.sha256.new" "$work/src.sha256"
# the real logs' tests read ../shared beside the source tree: the same folder, linked, never copied.
if [ -d ../shared ] && [ ! -e "$work/shared" ]; then ln -s "$(cd .. && pwd)/shared" "$work/shared"; fi
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INTERPROCEDURAL_OPTIMIZATION=OFF \
  -DTACKSIM_BUILD_BENCHMARKS=OFF >/dev/null
echo "mutate: building the unmutated tree in $build" >&2
cmake --build "$build" -j "$(nproc)" >/dev/null
exec python3 - "$src" "$build" "${1:-}" <<'PY'
import configparser, glob, os, re, shutil, subprocess, sys, time

src, build, only = sys.argv[1], sys.argv[2], sys.argv[3]
jobs = str(os.cpu_count() or 2)

mutants = []
for path in sorted(glob.glob(os.path.join(src, "tests/mutants/*.mutants"))):
    cp = configparser.RawConfigParser(comment_prefixes=("#",), inline_comment_prefixes=None, strict=True)
    cp.optionxform = str
    cp.read(path)
    for name in cp.sections():
        m = dict(cp[name])
        missing = {"file", "find", "replace", "tests"} - set(m)
        if missing:
            sys.exit(f"mutate: {os.path.relpath(path, src)}: [{name}]: no {', '.join(sorted(missing))}")
        m["name"], m["list"] = name, os.path.basename(path)
        if not only or re.search(only, name):
            mutants.append(m)


def ctest(regex=None):
    """ctest's status and the names of the tests that failed."""
    cmd = ["ctest", "--test-dir", build, "-j", jobs, "-E", r"^docs\.", "--timeout", "600"]
    if regex:
        cmd += ["-R", regex]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    failed = re.findall(r"^\s*\d+ - (\S+) \((?!Skipped|Disabled)", p.stdout, re.M)
    if regex and "No tests were found" in p.stdout:
        return None, []
    return p.returncode, failed


counts = {"killed": 0, "survived": 0, "stale": 0, "no build": 0, "no tests": 0}
start = time.time()
print(f"mutate: {len(mutants)} mutants", flush=True)
for m in mutants:
    t0 = time.time()
    path = os.path.join(src, m["file"])
    text = open(path).read()
    n = text.count(m["find"])
    if n != 1:
        counts["stale"] += 1
        print(f"stale     {m['name']} ({m['list']}): its text is in {m['file']} {n} times", flush=True)
        continue
    backup = path + ".unmutated"
    shutil.copy2(path, backup)
    try:
        open(path, "w").write(text.replace(m["find"], m["replace"]))
        b = subprocess.run(["cmake", "--build", build, "-j", jobs], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
        if b.returncode != 0:
            counts["no build"] += 1
            errors = [l for l in b.stdout.splitlines() if "error" in l][:1]
            print(f"no build  {m['name']}: {errors[0] if errors else 'the build failed'}", flush=True)
            continue
        status, failed = ctest(m["tests"])
        how = "by its tests"
        if status is None:
            counts["no tests"] += 1
            print(f"no tests  {m['name']}: no test matches {m['tests']}", flush=True)
            continue
        if status == 0:
            status, failed = ctest()
            how = "by the suite (not its own tests)"
        verdict = "killed" if status != 0 else "survived"
        counts[verdict] += 1
        caught = f" {how}: {', '.join(failed[:3])}" if failed else ""
        print(f"{verdict:9} {m['name']}{caught} ({time.time() - t0:.0f} s)", flush=True)
    finally:
        # back to the unmutated text, with a new time so that the next build compiles it again.
        shutil.copyfile(backup, path)
        os.remove(backup)
        os.utime(path)

print(f"mutate: {counts['killed']} killed, {counts['survived']} survived, {counts['stale']} stale, "
      f"{counts['no build']} did not build, {counts['no tests']} without tests; {time.time() - start:.0f} s", flush=True)
subprocess.run(["cmake", "--build", build, "-j", jobs], stdout=subprocess.DEVNULL)
sys.exit(0 if counts["killed"] == len(mutants) else 1)
PY
