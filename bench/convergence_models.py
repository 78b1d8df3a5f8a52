"""Convergence of the Exudyn model and the honesty of its error bars, on cases outside the
reference table.

    python bench/convergence_models.py [--workers N] [--quick]     # ~10 min on 2 cores (quick: ~2)

For every case it runs the ladder of discretisations L0 = start(case).coarser(), L1 = start(case)
(the default answer), L2, L3 (each halving n_el and dtau) without error estimates, on a pool.
It prints, per case and quantity: the default answer's error against L3 (the finest), its error
bar (3 |L1 - L0|, models/accuracy.py), whether the bar covers the error, and the observed orders
p01 = log2(|L1 - L0| / |L2 - L1|) and p12 = log2(|L2 - L1| / |L3 - L2|).  A summary counts the
cases where the bar covers the error, damped and undamped apart.
"""
import argparse
import math
import time
import warnings

from boomdeploy import Case
from boomdeploy.compare import sweep
from boomdeploy.compare.engines import ExudynEngine
from boomdeploy.compare.reference import observed_order
from boomdeploy.models.accuracy import SAFETY, start

warnings.simplefilter("ignore", DeprecationWarning)
INF = math.inf
QUANTITIES = ("tau_D", "w_lock", "theta_dot_lock")
FULL = [Case(k=k, m_T=m_T, m_R=m_R, zeta=zeta)
        for k in (0.01, 0.07, 0.5, 2.0, 7.0, 50.0, 100.0)
        for m_T, m_R in ((1.0, INF), (0.25, INF), (5.0, INF), (1.0, 0.5), (3.0, 2.0))
        for zeta in (0.05,)] + [Case(k=k, zeta=0.0, m_T=m_T, m_R=m_R) for k in (0.2, 2.0, 20.0)
                                for m_T, m_R in ((1.0, INF), (1.0, 0.5))]
QUICK = [Case(k=k, zeta=z) for k in (0.07, 2.0) for z in (0.05, 0.0)]


def ladder(case):
    L1 = start(case)
    return [L1.coarser(), L1, L1.finer(), L1.finer().finer()]


def order(a, b, c) -> float:
    p = observed_order(a, b, c)
    return math.nan if p is None else p


def main(cases, workers):
    t0 = time.perf_counter()
    groups = {}                                   # cases sharing a ladder: one sweep, all on the pool
    for c in cases:
        groups.setdefault(tuple(ladder(c)), []).append(c)
    rows = {}
    for rungs, group in groups.items():
        engs = [ExudynEngine(d.n_el, d.dtau, estimate=False) for d in rungs]
        res = sweep(engs, group, workers=workers, progress=True, cache_dir=".boomdeploy-cache")
        for i, c in enumerate(group):                 # rows are case-major, engines inner
            rows[c] = res.rows[i * len(engs):(i + 1) * len(engs)]
    covered = {True: [0, 0], False: [0, 0]}   # damped: [covered, total]
    print("| case | q | L1 (default) | L3 (finest) | error | bar | covered | p01 | p12 |")
    print("|---|---|---|---|---|---|---|---|---|")
    for case, r in rows.items():
        if not all(x["status"] == "locked" for x in r):
            print(f"| {case} | - | statuses {[x['status'] for x in r]} |")
            continue
        for q in QUANTITIES:
            v = [x[q] for x in r]
            err, bar = abs(v[1] - v[3]), SAFETY * abs(v[1] - v[0])
            ok = err <= bar
            if q != "theta_dot_lock":
                covered[case.zeta > 0][0] += ok
                covered[case.zeta > 0][1] += 1
            print(f"| k={case.k:g} m_T={case.m_T:g} m_R={case.m_R:g} zeta={case.zeta:g} | {q} | {v[1]:.6g} | "
                  f"{v[3]:.6g} | {err:.2g} | {bar:.2g} | {'yes' if ok else 'NO'} | {order(*v[:3]):.2f} | "
                  f"{order(*v[1:]):.2f} |")
    for damped, (ok, n) in covered.items():
        print(f"{'damped' if damped else 'undamped'}: the bar covers the error of tau_D and w_lock in {ok} of {n}")
    print(f"total wall time {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    p = argparse.ArgumentParser()
    p.add_argument("--quick", action="store_true")
    p.add_argument("--workers", type=int)
    a = p.parse_args()
    main(QUICK if a.quick else FULL, a.workers)
