"""The main job's speed: cold `boomdeploy reproduce` (the full plan) of this checkout against
revision f0a8030 (issue 15, point 6), side by side in one run, plus this checkout warm.

Each run is a new process (``python -m boomdeploy reproduce --out DIR --workers 2``) on a fresh
output folder (so an empty cache); the old and new runs are interleaved, so each pair sees the
same load on the shared machine.  Wall time and CPU seconds (resource.getrusage of the children:
the run and its pool workers, less noisy than wall time on a loaded machine) are printed, min and
median, and their ratios.  Then the warm run (everything cached) on the last new output folder,
and the claims verdicts of both revisions side by side (any that differ are listed).

The old revision needs its own checkout and venv (once, from the pip cache), and one run before
the pair so that its numba cache is compiled (a first run compiles for a minute):
    git worktree add /tmp/old f0a8030      # or --detach /tmp/main main, to measure against main
    python3 -m venv /tmp/old/.venv && /tmp/old/.venv/bin/pip install -q -e /tmp/old[test]
    (cd /tmp && /tmp/old/.venv/bin/python -m boomdeploy reproduce --quick --out /tmp/warmup -q)

Targets (issue 15): cold <= 1/3 of f0a8030's time, the same claims verdicts; warm <= 3 s.

Run: .venv/bin/python bench/bench_reproduce.py [--old /tmp/old] [--repeats 2] [--warm 3]
(the label printed for the old revision is its checkout's commit)
"""
from __future__ import annotations

import argparse
import csv
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def timed(python: str, out: Path) -> tuple[float, float]:
    """(wall s, CPU s of the process and its workers) of one reproduce run into ``out``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    subprocess.run([python, "-m", "boomdeploy", "reproduce", "--out", str(out), "--workers", "2",
                    "--no-progress"],                   # both revisions' spelling of quiet
                   check=True, stdout=subprocess.DEVNULL, cwd=out.parent)   # not a checkout: its own package
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def verdicts(out: Path) -> dict[str, tuple[str, str]]:
    with open(out / "claims.csv") as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    return {r["id"]: (r["verdict"], r["ours"]) for r in rows}


def stats(xs) -> str:
    return f"min {min(xs):7.1f}  median {statistics.median(xs):7.1f}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--old", default="/tmp/old", help="checkout of f0a8030 with its own .venv")
    ap.add_argument("--repeats", type=int, default=2, help="cold runs of each revision")
    ap.add_argument("--warm", type=int, default=3, help="warm runs of this checkout")
    a = ap.parse_args()
    old_py = str(Path(a.old) / ".venv" / "bin" / "python")
    old = subprocess.run(["git", "-C", a.old, "rev-parse", "--short", "HEAD"], capture_output=True,
                         text=True).stdout.strip() or "old"        # the label of the older revision
    new_py = sys.executable
    work = Path(tempfile.mkdtemp(prefix="bench_reproduce_")).resolve()
    res = {"old": [], "new": []}
    for i in range(a.repeats):
        for name, py in (("old", old_py), ("new", new_py)):      # interleaved: each pair sees the same load
            out = work / f"{name}{i}"
            w, c = timed(py, out)
            res[name].append((w, c))
            print(f"cold {name} run {i + 1}: wall {w:6.1f} s, CPU {c:6.1f} s", flush=True)
    warm = [timed(new_py, work / f"new{a.repeats - 1}") for _ in range(a.warm)]
    print()
    print(f"{'':14}{'wall s':^32}{'CPU s':^32}")
    for name, rs in ((f"{old} cold", res["old"]), ("this cold", res["new"]), ("this warm", warm)):
        print(f"{name:<14}{stats([r[0] for r in rs])}   {stats([r[1] for r in rs])}")
    for q, j in (("wall", 0), ("CPU", 1)):
        o, n = [r[j] for r in res["old"]], [r[j] for r in res["new"]]
        pairs = [b / a_ for a_, b in zip(o, n)]
        print(f"ratio this/{old} cold, {q}: median {statistics.median(n) / statistics.median(o):.3f}, "
              f"per pair {', '.join(f'{x:.3f}' for x in pairs)} (target <= 0.333)")
    print(f"warm: median {statistics.median(r[0] for r in warm):.2f} s wall (target <= 3 s)")
    old_v, new_v = verdicts(work / "old0"), verdicts(work / "new0")
    print(f"\nclaims verdicts ({old} -> this):")
    for cid in sorted(set(old_v) | set(new_v), key=lambda c: int(c[1:])):
        o, n = old_v.get(cid, ("-", "")), new_v.get(cid, ("-", ""))
        mark = "same" if o[0] == n[0] else "DIFFERS"
        print(f"  {cid:<4} {o[0]:>10} -> {n[0]:<10} {mark}")
        if mark != "same":
            print(f"       old: {o[1]}\n       new: {n[1]}")
    print(f"\noutputs in {work}")


if __name__ == "__main__":
    main()
