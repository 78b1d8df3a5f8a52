"""Where the main job's time goes: one cold (or warm) `reproduce` (full plan) profiled by stage.

Prints, per stage: wall seconds, CPU seconds of the parent and of the sweep points (timed in the
worker around each point), per engine and discretisation the points computed and their CPU
seconds; then the whole run's worker CPU (getrusage of the reaped pool), what of it is not sweep
points (figures, histories, start-up), and the pool's idle share (workers x wall against their CPU;
on a shared machine that includes the time other work took the cores).

Run: .venv/bin/python bench/profile_reproduce.py [--out DIR] [--workers 2] [--quick]
(an existing DIR is a warm run: its cache is read)
"""
from __future__ import annotations

import argparse
import collections
import json
import os
import resource
import sys
import tempfile
import time
from pathlib import Path


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=None)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    out = Path(a.out or tempfile.mkdtemp(prefix="profile_reproduce_"))
    log = Path(tempfile.mkdtemp(prefix="profile_log_"))

    import importlib

    R = importlib.import_module("boomdeploy.compare.reproduce")
    S = importlib.import_module("boomdeploy.compare.sweep")

    row0 = S.record

    def row(point):                      # in the worker: the point's CPU, appended to a per-pid log
        t = time.process_time()
        r = row0(point)
        dt = time.process_time() - t
        e = point.engine
        opts = json.loads(e.key)["options"] if e.name == "exudyn" else {}
        what = e.name + (f" n_el={opts['n_el']} dtau={opts['dtau']:g}" if opts else "") + \
            (" (default N)" if e.name == "ritz" else "") + \
            (" +postlock" if getattr(e, "post_lock_periods", None) else "")
        with open(log / f"{os.getpid()}.jsonl", "a") as f:
            f.write(json.dumps({"what": what, "cpu": dt, "t": time.time()}) + "\n")
        return r

    S.record = row
    stages = []
    Progress = R.stages.Progress

    def usage():
        s, c = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
        return time.perf_counter(), s.ru_utime + s.ru_stime, c.ru_utime + c.ru_stime, time.time()

    class Profiled(Progress):
        def stage(self, name, open_ended=False):
            stages.append((name, usage()))
            super().stage(name, open_ended)

    R.stages.Progress = Profiled
    t0 = usage()
    R.reproduce(out, R.QUICK if a.quick else R.FULL, workers=a.workers, progress=False)
    stages.append(("end", usage()))
    points = []
    for p in log.glob("*.jsonl"):
        points += [json.loads(x) for x in p.read_text().splitlines()]
    print(f"{'stage':<72}{'wall':>7}{'parent':>8}{'points':>8}")
    for (name, u), (_, v) in zip(stages, stages[1:]):
        inside = [p for p in points if u[3] <= p["t"] < v[3]]
        print(f"{name[:71]:<72}{v[0] - u[0]:7.1f}{v[1] - u[1]:8.1f}{sum(p['cpu'] for p in inside):8.1f}")
        by = collections.defaultdict(lambda: [0, 0.0])
        for p in inside:
            by[p["what"]][0] += 1
            by[p["what"]][1] += p["cpu"]
        for what, (n, cpu) in sorted(by.items(), key=lambda x: -x[1][1]):
            print(f"    {what:<50}{n:6d} points {cpu:7.1f} s CPU ({cpu / n * 1e3:.0f} ms each)")
    end = stages[-1][1]
    wall, kids, pts = end[0] - t0[0], end[2] - t0[2], sum(p["cpu"] for p in points)
    print(f"total: wall {wall:.1f} s, parent CPU {end[1] - t0[1]:.1f} s, workers CPU {kids:.1f} s "
          f"(points {pts:.1f} s, the rest {kids - pts:.1f} s: figures, histories, start-up), "
          f"pool idle {max(0.0, 1 - kids / (a.workers * wall)):.0%} of {a.workers} x wall; outputs in {out}")


if __name__ == "__main__":
    sys.exit(main())
