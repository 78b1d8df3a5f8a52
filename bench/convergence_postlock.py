"""Modal convergence of the post-lock-up peak root moment (reduced/postlock.py, memo eq 14).

    python bench/convergence_postlock.py          # ~5 min on one core

For f4 lock-up states over m_T 0.25-5, m_R 0.5-inf and k 0.1, 1 (2 periods), it compares the
default (modes chosen to MODAL_TOL = 1e-3) with 240 modes (Richardson where monotone) and prints
the relative difference, the default's stated error and N, and whether the stated errors cover the
difference.  The last line is the band that docs and README quote.
"""
import math
import time

from boomdeploy import Case
from boomdeploy.reduced import deploy, lock_state
from boomdeploy.reduced import postlock as pl

INF = math.inf


def main():
    t0 = time.perf_counter()
    worst, covered, n = 0.0, 0, 0
    print("| k | m_T | m_R | default M_R_peak | N | stated rel. error | 240 modes | rel. difference | covered |")
    print("|---|---|---|---|---|---|---|---|---|")
    for k in (0.1, 1.0):
        for m_T in (0.25, 1.0, 5.0):
            for m_R in (0.5, 2.0, INF):
                case = Case(k=k, m_T=m_T, m_R=m_R)
                st = lock_state(deploy(case, "f4"))
                d = pl.post_lock(case, st, periods=2.0)
                f = pl.post_lock(case, st, periods=2.0, n_modes=240)
                rel = abs(d.M_R_peak - f.M_R_peak) / f.M_R_peak
                ok = abs(d.M_R_peak - f.M_R_peak) <= d.info["M_R_peak_error"] + f.info["M_R_peak_error"]
                worst, covered, n = max(worst, rel), covered + ok, n + 1
                print(f"| {k:g} | {m_T:g} | {m_R:g} | {d.M_R_peak:.6g} | {d.info['n_modes']} | "
                      f"{d.info['M_R_peak_error'] / d.M_R_peak:.1e} | {f.M_R_peak:.6g} | {rel:.1e} | "
                      f"{'yes' if ok else 'NO'} |", flush=True)
    print(f"\nworst relative difference of the default from 240 modes: {worst:.2e}; "
          f"stated errors cover it in {covered} of {n}; {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
