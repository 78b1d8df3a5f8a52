"""Sweeps through the process pool: speed-up on 2 cores over 1, and peak memory of an Exudyn sweep.

1. The same Exudyn sweep (n_el = 8, dtau = 1e-3, N log-spaced k in [0.01, 10], m_T = 1, fixed hub)
   with workers = 1 and workers = 2, no cache, side by side; repeated, medians.
2. Peak resident memory of a 200-point Exudyn sweep (n_el = 16, dtau = 1e-3, 2 workers): the
   largest of this process and of any worker (getrusage), and their sum as an upper bound.

Run: .venv/bin/python bench/bench_sweep.py [--points N] [--repeats R]
"""
from __future__ import annotations

import argparse
import os
import resource
import statistics
import time

import numpy as np

from boomdeploy import Case
from boomdeploy.compare import ExudynEngine, sweep


def cpu(who):
    r = resource.getrusage(who)
    return r.ru_utime + r.ru_stime


def timed(engines, cases, workers):
    """Wall time, result, and CPU seconds used (this process plus finished workers)."""
    c = cpu(resource.RUSAGE_SELF) + cpu(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    res = sweep(engines, cases, workers=workers, progress=False)
    return time.perf_counter() - t, res, cpu(resource.RUSAGE_SELF) + cpu(resource.RUSAGE_CHILDREN) - c


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=80)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    print(f"cores: {os.cpu_count()}")
    engines = [ExudynEngine(n_el=8, dtau=1e-3, estimate=False)]
    cases = [Case(k) for k in np.geomspace(0.01, 10, args.points)]
    engines[0](cases[0])                    # imports and caches in this process (inherited by fork)
    t1, t2, c1, c2 = [], [], [], []
    for _ in range(args.repeats):          # interleaved, so both see the same machine load
        a, r1, ca = timed(engines, cases, 1)
        b, r2, cb = timed(engines, cases, 2)
        t1.append(a)
        t2.append(b)
        c1.append(ca)
        c2.append(cb)
        assert [r["tau_D"] for r in r1.rows] == [r["tau_D"] for r in r2.rows]
    m1, m2 = statistics.median(t1), statistics.median(t2)
    print(f"1. Exudyn sweep, {args.points} points, n_el = 8: 1 worker {m1:.2f} s, 2 workers {m2:.2f} s "
          f"(medians of {args.repeats}); speed-up {m1 / m2:.2f} x (target >= 1.8 x)")
    print(f"   CPU seconds, serial {statistics.median(c1):.2f}, pool (workers + this process) "
          f"{statistics.median(c2):.2f}: the pool's extra work is their difference")

    cases = [Case(k) for k in np.geomspace(0.01, 10, 200)]
    t, res = timed([ExudynEngine(n_el=16, dtau=1e-3, estimate=False)], cases, 2)
    me = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    child = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(f"2. Exudyn sweep, 200 points, n_el = 16, 2 workers: {t:.1f} s, {len(res.failures)} without lock-up; "
          f"peak RSS: this process {me:.0f} MiB, largest worker {child:.0f} MiB, "
          f"upper bound (this + 2 workers) {me + 2 * child:.0f} MiB (target < 1024 MiB)")


if __name__ == "__main__":
    main()
