"""Convergence of the ritz level in N against the full (Exudyn) model, with error bars.

    python bench/convergence_ritz.py              # k = 0.01 .. 100, three families (~10 min on 2 cores)
    python bench/convergence_ritz.py --quick      # k = 0.1, 1, 10; N <= 8; coarser reference

Families (m_T = 1): "damped" zeta = 0.02, fixed hub; "free hub" zeta = 0.02, m_R = 1; "undamped"
zeta = 0, fixed hub (first passages of a rough theta(tau): fragile, see docs/models.md).
Reference: the Exudyn model at n_el = 64, dtau = 2.5e-4; its error bar is the difference from
n_el = 32, dtau = 5e-4 (w_lock converges first order in dtau, so this bounds the finer run's error
generously).  The project's reference table (compare/reference.py) had no data shipped
(reference.json) when this was written: these runs stand in for it, and when it is shipped the
script also prints ritz against it.  Peak root moments (2 periods of the locked boom's first
mode) for k <= 1 and the fixed hub, where the Exudyn peak converges (docs/models.md, open points);
not for the free hub: there the Exudyn post-lock-up run at n_el = 64 does not finish (k = 0.1,
m_R = 1: > 60 s of wall time at dtau = 5e-4 and 2.5e-4, against 4 s at n_el = 32).

Prints, per family: the reference with its bar; ritz minus reference for N = 1, 2, 4, 8, 16 in
tau_D, w_lock and M_R_peak ("*": within bar + 1e-3 for tau_D, bar + 1e-3 for w_lock); the smallest
N within the bar + 1e-3 in tau_D; and the self-convergence |x(N) - x(16)|.  The points are cached
(compare.sweep), so a rerun recomputes nothing.
"""
from __future__ import annotations

import argparse
import math
import time

from boomdeploy import Case
from boomdeploy.compare import sweep
from boomdeploy.compare.engines import ExudynEngine, ReducedEngine

FAMILIES = {"damped": dict(zeta=0.02), "free hub": dict(zeta=0.02, m_R=1.0), "undamped": dict(zeta=0.0)}
TOL = 1e-3          # the margin over the reference's error bar (tau_D)
PERIODS = 2.0
K_PEAK = 1.0        # largest k with a post-lock-up peak


def value(row, name):
    v = row.get(name) if row and row["status"] == "locked" else None
    return math.nan if v is None else float(v)


def fmt(x, width=10, spec="+.1e"):
    return ("-" if not math.isfinite(x) else f"{x:{spec}}").rjust(width)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--cache", default=".boomdeploy-cache")
    a = ap.parse_args()
    ks = (0.1, 1.0, 10.0) if a.quick else (0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0)
    Ns = (1, 2, 4, 8) if a.quick else (1, 2, 4, 8, 16)
    fine, coarse = ((32, 5e-4), (16, 1e-3)) if a.quick else ((64, 2.5e-4), (32, 5e-4))
    t0 = time.perf_counter()
    table = {}
    for fam, extra in FAMILIES.items():
        for k in ks:
            case = Case(k, **extra)
            peak = PERIODS if (k <= K_PEAK and fam == "damped") else None
            engines = [ExudynEngine(*fine, post_lock_periods=peak, estimate=False),
                       ExudynEngine(*coarse, post_lock_periods=peak, estimate=False)]
            engines += [ReducedEngine("ritz", peak, modes=N) for N in Ns]
            table[fam, k] = (case, engines)
    points = [(c, e) for c, es in table.values() for e in es]
    res = {}
    all_engines = {e.key: e for _, e in points}
    by_key = {}
    for c, e in points:
        by_key.setdefault(e.key, []).append(c)
    for key, cases in by_key.items():
        out = sweep([all_engines[key]], cases, cache_dir=a.cache, workers=a.workers, progress=False).rows
        for c, r in zip(cases, out):
            res[key, c] = r
    print(f"ritz convergence against Exudyn (n_el, dtau) = {fine}, bar = |{fine} - {coarse}|; "
          f"m_T = 1; {time.perf_counter() - t0:.0f} s")
    smallest = {}
    for fam in FAMILIES:
        print(f"\n## {fam}: {FAMILIES[fam]}\n")
        print("| k | tau_D ref | bar | w_lock ref | bar | M_R_peak ref | bar |")
        print("|---|---|---|---|---|---|---|")
        for k in ks:
            case, es = table[fam, k]
            f, c = res[es[0].key, case], res[es[1].key, case]
            cells = []
            for q in ("tau_D", "w_lock", "M_R_peak"):
                cells += [fmt(value(f, q), 10, ".6f"), fmt(abs(value(f, q) - value(c, q)), 8, ".1e")]
            print(f"| {k:g} | " + " | ".join(cells) + " |")
        for q, label in (("tau_D", "tau_D"), ("w_lock", "w_lock"), ("M_R_peak", "M_R_peak")):
            print(f"\n{label}: ritz N minus reference (* within bar + {TOL:g})\n")
            print("| k | " + " | ".join(f"N = {N}" for N in Ns) + " |")
            print("|---|" + "---|" * len(Ns))
            for k in ks:
                case, es = table[fam, k]
                f, c = res[es[0].key, case], res[es[1].key, case]
                ref, bar = value(f, q), abs(value(f, q) - value(c, q))
                cells = []
                for e in es[2:]:
                    d = value(res[e.key, case], q) - ref
                    ok = abs(d) <= bar + TOL
                    cells.append(fmt(d) + ("*" if ok else " "))
                    if q == "tau_D" and ok and (fam, k) not in smallest:
                        smallest[fam, k] = e.modes
                print(f"| {k:g} | " + " | ".join(cells) + " |")
        print(f"\nself-convergence |x(N) - x({Ns[-1]})|, tau_D / w_lock\n")
        print("| k | " + " | ".join(f"N = {N}" for N in Ns[:-1]) + " |")
        print("|---|" + "---|" * (len(Ns) - 1))
        for k in ks:
            case, es = table[fam, k]
            last = res[es[-1].key, case]
            cells = [f"{fmt(abs(value(res[e.key, case], 'tau_D') - value(last, 'tau_D')), 7)} / "
                     f"{fmt(abs(value(res[e.key, case], 'w_lock') - value(last, 'w_lock')), 7)}" for e in es[2:-1]]
            print(f"| {k:g} | " + " | ".join(cells) + " |")
    print(f"\nsmallest N with |tau_D - ref| <= bar + {TOL:g}\n")
    print("| k | " + " | ".join(FAMILIES) + " |")
    print("|---|" + "---|" * len(FAMILIES))
    for k in ks:
        print(f"| {k:g} | " + " | ".join(str(smallest.get((fam, k), "none")) for fam in FAMILIES) + " |")
    failed = [(r["model"], key, c) for (key, c), r in res.items() if r["status"] != "locked"]
    print(f"\nnot locked: {len(failed)}" + "".join(f"\n  {m} {c}: {res[key, c]['reason']}" for m, key, c in failed))
    against_reference_table(Ns, a.workers, a.cache)
    print(f"total {time.perf_counter() - t0:.0f} s")


def against_reference_table(Ns, workers, cache):
    """The same differences against the project's reference table (compare/reference.py), when
    its data file is shipped: value +- bar per case, ritz N minus it ("*": within bar + TOL)."""
    from boomdeploy.compare import reference

    try:
        table = reference.load()
    except FileNotFoundError:
        print("\ncompare/reference.json is not shipped yet: no comparison with the reference table")
        return
    engines = {(N, r.post_lock_periods): ReducedEngine("ritz", r.post_lock_periods, modes=N)
               for r in table for N in Ns}
    rows = {}
    for (N, periods), e in engines.items():
        cases = [r.case for r in table if r.post_lock_periods == periods]
        for c, row in zip(cases, sweep([e], cases, cache_dir=cache, workers=workers, progress=False).rows):
            rows[N, c] = row
    for q in ("tau_D", "w_lock", "M_R_peak"):
        print(f"\n{q} against the reference table: ritz N minus reference (* within bar + {TOL:g})\n")
        print("| case | reference | bar | " + " | ".join(f"N = {N}" for N in Ns) + " |")
        print("|---|---|---|" + "---|" * len(Ns))
        for r in table:
            ref, bar = r.value(q), getattr(r.errors, q)
            if not math.isfinite(ref):
                continue
            cells = []
            for N in Ns:
                d = value(rows[N, r.case], q) - ref
                cells.append(fmt(d) + ("*" if abs(d) <= bar + TOL else " "))
            print(f"| {r.name}{' (fragile)' if r.fragile else ''} | {ref:.6f} | {bar:.1e} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
