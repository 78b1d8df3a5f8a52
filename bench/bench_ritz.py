"""Speed of the ritz level against the Exudyn model at equal agreement with the reference, and the
threshold map computed with it, measured side by side in one run.

    python bench/bench_ritz.py                 # about 2 minutes
    python bench/bench_ritz.py --repeats 9

1. k = 1, m_T = 1, fixed hub, zeta = 0.02 and 0: reference = Exudyn n_el = 64, dtau = 2.5e-4.
   The ritz level at its default N (median wall time, histories included) and every Exudyn
   discretisation of a grid, each with its |tau_D - ref| and |w_lock - ref|; the cheapest Exudyn
   run that agrees with the reference at least as well as ritz in both gives the ratio.
2. The threshold map of ``boomdeploy reproduce`` (FULL plan: 24 cells of (m_R, m_T), its k scan
   and bisections, both criteria) with the ritz engine on 2 worker processes, no cache.

Targets (issue 14): one solve <= 10 ms and >= 50x faster than Exudyn at equal agreement; the map
<= 10 s on 2 cores.  The machine is shared: read the ratios.
"""
from __future__ import annotations

import argparse
import statistics
import tempfile
import time
import warnings
from pathlib import Path

from boomdeploy import Case
from boomdeploy.compare.engines import ReducedEngine
from boomdeploy.compare.reproduce import FULL, Run, threshold
from boomdeploy.models import deploy as exudyn
from boomdeploy.reduced import deploy
from boomdeploy.reduced.ritz import default_modes

warnings.simplefilter("ignore", DeprecationWarning)
GRID = [(n, dt) for n in (4, 8, 16, 32) for dt in (4e-3, 2e-3, 1e-3, 5e-4)]


def median_time(fn, repeats):
    times, out = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def one_solve(zeta, repeats):
    case = Case(1.0, zeta=zeta)
    ref = exudyn(case, n_el=64, dtau=2.5e-4, estimate=False)
    deploy(case, "ritz")                                        # load the compiled code
    t_r, r = median_time(lambda: deploy(case, "ritz"), 5 * repeats)
    err = lambda d: (abs(d.tau_D - ref.tau_D), abs(d.w_lock - ref.w_lock))   # noqa: E731
    er = err(r)
    print(f"\n1. k = 1, zeta = {zeta:g}: reference Exudyn (64, 2.5e-4) tau_D = {ref.tau_D:.6f}, "
          f"w_lock = {ref.w_lock:+.6f}")
    print("   engine                 wall [ms]   |d tau_D|   |d w_lock|")
    print(f"   ritz N = {default_modes(case.k):<2d}            {1e3 * t_r:9.2f}   {er[0]:9.1e}   {er[1]:9.1e}")
    best = None
    for n, dt in GRID:
        t_e, e = median_time(lambda: exudyn(case, n_el=n, dtau=dt, estimate=False), max(1, repeats // 2))
        ee = err(e) if e.locked else (float("inf"),) * 2
        ok = ee[0] <= er[0] and ee[1] <= er[1]
        print(f"   exudyn ({n:2d}, {dt:6.0e})      {1e3 * t_e:9.2f}   {ee[0]:9.1e}   {ee[1]:9.1e}"
              f"{'   as good as ritz' if ok else ''}")
        if ok and (best is None or t_e < best[0]):
            best = (t_e, n, dt)
    if best:
        print(f"   cheapest Exudyn at equal agreement: ({best[1]}, {best[2]:g}) {1e3 * best[0]:.1f} ms -> "
              f"ritz is {best[0] / t_r:.0f}x faster (targets: >= 50x, <= 10 ms)")
    else:
        print("   no Exudyn run on the grid agrees with the reference as well as ritz")


def threshold_map(workers):
    cells = [(mr, mt) for mt in FULL.map_m_T for mr in FULL.map_m_R]
    deploy(Case(1.0), "ritz")
    with tempfile.TemporaryDirectory() as tmp:
        run = Run(Path(tmp), FULL, workers=workers, progress=False)
        t = time.perf_counter()
        maps = threshold(run, lambda: ReducedEngine("ritz"), cells)
        wall = time.perf_counter() - t
        n = len(list(Path(tmp, "cache").glob("*.json")))
    found = sum(v == v for m in maps.values() for v in m.values())
    print(f"\n2. threshold map with ritz (FULL plan, {len(cells)} cells, both criteria): {wall:.1f} s for {n} "
          f"solves on {workers} workers, {found} of {2 * len(cells)} thresholds found (target <= 10 s)")


if __name__ == "__main__":
    p = argparse.ArgumentParser()
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--workers", type=int, default=2)
    a = p.parse_args()
    for zeta in (0.02, 0.0):
        one_solve(zeta, a.repeats)
    threshold_map(a.workers)
