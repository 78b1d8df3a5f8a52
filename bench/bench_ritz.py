"""Speed of the ritz level against the Exudyn model at equal agreement with the reference, and the
threshold map computed with it, measured side by side in one run.

    python bench/bench_ritz.py                 # about 4 minutes
    python bench/bench_ritz.py --repeats 9 --no-map

1. k = 1, m_T = 1, fixed hub, zeta = 0.02 and 0: reference = Exudyn n_el = 64, dtau = 2.5e-4.
   The ritz level at its default N (median wall and CPU time, histories included) and every Exudyn
   discretisation of a grid, each with its |tau_D - ref| and |w_lock - ref|.  Equal agreement read
   two ways: (a) the issue's: the cheapest (coarsest) Exudyn run at least as close to the
   reference as ritz in both; (b) a stricter one for ritz: the cheapest within ritz's own
   truncation error (|ritz(N) - ritz(16)|) in both, since ritz's closeness in (a) may be partly a
   cancellation.
2. The threshold map of ``boomdeploy reproduce`` (FULL plan: 24 cells of (m_R, m_T), its k scan
   guided by the f4 and linear maps as reproduce guides it, and bisections, both criteria) with
   the ritz engine on 2 worker processes, no cache; its k* printed, to compare across revisions.

Targets (issue 14): one solve <= 10 ms and >= 50x faster than Exudyn at equal agreement; the map
<= 10 s on 2 cores.  The machine is shared: read the ratios.
"""
from __future__ import annotations

import argparse
import resource
import statistics
import tempfile
import time
import warnings
from pathlib import Path

from boomdeploy import Case
from boomdeploy.compare.engines import ReducedEngine
from boomdeploy.compare.reproduce import FULL, GUIDES, Run, threshold
from boomdeploy.models import deploy as exudyn
from boomdeploy.reduced import deploy
from boomdeploy.reduced.ritz import default_modes

warnings.simplefilter("ignore", DeprecationWarning)
GRID = [(n, dt) for n in (4, 8, 16, 32) for dt in (4e-3, 2e-3, 1e-3, 5e-4)] + [(32, 2.5e-4), (64, 5e-4)]


def cpu_seconds():
    """User + system CPU seconds of this process and its finished children (the pool workers):
    on a shared machine the wall time also counts other sessions' load."""
    return sum(getattr(resource.getrusage(who), f) for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)
               for f in ("ru_utime", "ru_stime"))


def median_time(fn, repeats):
    """Median wall and CPU seconds of ``fn()`` over ``repeats`` calls, and its last result."""
    walls, cpus, out = [], [], None
    for _ in range(repeats):
        t, c = time.perf_counter(), time.process_time()
        out = fn()
        walls.append(time.perf_counter() - t)
        cpus.append(time.process_time() - c)
    return statistics.median(walls), statistics.median(cpus), out


def one_solve(zeta, repeats):
    case = Case(1.0, zeta=zeta)
    ref = exudyn(case, n_el=64, dtau=2.5e-4, estimate=False)
    deploy(case, "ritz")                                        # load the compiled code
    t_r, c_r, r = median_time(lambda: deploy(case, "ritz"), 5 * repeats)
    err = lambda d: (abs(d.tau_D - ref.tau_D), abs(d.w_lock - ref.w_lock))   # noqa: E731
    er = err(r)
    r16 = deploy(case, "ritz", modes=16)
    trunc = (abs(r.tau_D - r16.tau_D), abs(r.w_lock - r16.w_lock))    # ritz's own truncation in N
    print(f"\n1. k = 1, zeta = {zeta:g}: reference Exudyn (64, 2.5e-4) tau_D = {ref.tau_D:.6f}, "
          f"w_lock = {ref.w_lock:+.6f}")
    print(f"   ritz's truncation at its N (against N = 16): tau_D {trunc[0]:.1e}, w_lock {trunc[1]:.1e}")
    print("   engine                 wall [ms]   CPU [ms]   |d tau_D|   |d w_lock|")
    print(f"   ritz N = {default_modes(case.k):<2d}            {1e3 * t_r:9.2f}  {1e3 * c_r:9.2f}   {er[0]:9.1e}   "
          f"{er[1]:9.1e}   ({r.info['n_steps']} steps, {r.info['n_rhs']} right-hand sides)")
    # equal agreement, two readings: (a) as close to the reference as ritz is; (b) within ritz's own
    # truncation error (its agreement in (a) may be partly a cancellation)
    best = {"a": None, "b": None}
    max_time = 0.0
    for n, dt in GRID:
        t_e, c_e, e = median_time(lambda: exudyn(case, n_el=n, dtau=dt, estimate=False), max(1, repeats // 2))
        ee = err(e) if e.locked else (float("inf"),) * 2
        max_time = max(max_time, t_e)
        ok = {"a": ee[0] <= er[0] and ee[1] <= er[1], "b": ee[0] <= trunc[0] and ee[1] <= trunc[1]}
        print(f"   exudyn ({n:2d}, {dt:7.1e})     {1e3 * t_e:9.2f}  {1e3 * c_e:9.2f}   {ee[0]:9.1e}   {ee[1]:9.1e}"
              + "".join(f"   ({m})" for m in "ab" if ok[m]))
        for m in "ab":
            if ok[m] and (best[m] is None or t_e < best[m][0]):
                best[m] = (t_e, c_e, n, dt)
    for m, what in (("a", "as close to the reference as ritz"), ("b", "within ritz's truncation error")):
        if best[m]:
            t_e, c_e, n, dt = best[m]
            print(f"   ({m}) cheapest Exudyn {what}: ({n}, {dt:g}) {1e3 * t_e:.1f} ms -> ritz {t_e / t_r:.0f}x "
                  f"faster in wall time, {c_e / c_r:.0f}x in CPU time (targets: >= 50x, <= 10 ms)")
        else:
            t_max = 1e3 * max_time
            print(f"   ({m}) no Exudyn run on the grid is {what}: ritz is more than "
                  f"{max_time / t_r:.0f}x faster than the dearest one ({t_max:.0f} ms)")


def threshold_map(workers):
    """The ritz map as ``reproduce`` computes it: its scan guided by the f4 and linear maps
    (compare/reproduce/threshold.py GUIDES; computed first, timed apart), then the bisections."""
    cells = [(mr, mt) for mt in FULL.map_m_T for mr in FULL.map_m_R]
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        with Run(Path(tmp), FULL, workers=workers, progress=False) as run:
            guides = [m for name in GUIDES["ritz"] for m in threshold(run, lambda: ReducedEngine(name), cells).values()]
        t_guides = time.perf_counter() - t
        n_guides = len(list(Path(tmp, "cache").glob("*.json")))
        # a run of its own: its pool's workers are reaped at its end, so that their CPU is counted
        t, cpu = time.perf_counter(), cpu_seconds()
        with Run(Path(tmp), FULL, workers=workers, progress=False) as run:
            maps = threshold(run, lambda: ReducedEngine("ritz"), cells, guides)
        wall, cpu = time.perf_counter() - t, cpu_seconds() - cpu
        n = len(list(Path(tmp, "cache").glob("*.json"))) - n_guides
    found = sum(v == v for m in maps.values() for v in m.values())
    print(f"\n2. threshold map with ritz (FULL plan, {len(cells)} cells, both criteria, guided by "
          f"{' and '.join(GUIDES['ritz'])} as in reproduce): {wall:.1f} s for {n} solves on {workers} workers "
          f"(pool start included; {cpu:.1f} CPU s of this process and its workers), {found} of {2 * len(cells)} thresholds found (target <= 10 s); "
          f"the guides' maps before it: {t_guides:.1f} s for {n_guides} solves")
    for crit, m in maps.items():
        print(f"   k* {crit}: " + " ".join(f"{m[c]:.4g}" for c in cells))


if __name__ == "__main__":
    p = argparse.ArgumentParser()
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--no-map", action="store_true", help="skip the threshold map")
    a = p.parse_args()
    for zeta in (0.02, 0.0):
        one_solve(zeta, a.repeats)
    if not a.no_map:
        threshold_map(a.workers)
