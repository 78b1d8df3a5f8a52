"""Convergence of the MuJoCo engine in its own discretisation: hinges N and RK4 step dt.

    .venv/bin/python bench/convergence_mujoco.py [--quick] [--case "k = 30"]

For each case: tau_D, w_lock, M_R_peak (post-lock window of 2 periods) at N = 5, 10, 20, 40
(the cases with k > 3 at N = 10, 20, 40, 80 without the post-lock window; the default step), the
observed order p = log2(|X_N - X_2N| / |X_2N - X_4N|), the chain's peak curvature over the
deployment and where it is (max |q_i| N: where the chain is short of resolving the layer the root
spring bends, it sits at the root hinge and still grows with N), and the Exudyn model's answer
with its error bar (models/accuracy.py) beside it; then dt = 1e-4, 5e-5, 2.5e-5 at N = 20.
Prints the tables docs/mujoco.md quotes.
"""
from __future__ import annotations

import argparse
import math
import time

from boomdeploy import Case
from boomdeploy.compare import get_engine
from boomdeploy.compare.engines.mujoco_chain import Chain, States
from boomdeploy.compare.engines.mujoco import MujocoEngine

CASES = {"free hub, k = 1, zeta = 0.05": Case(1.0, m_R=2.0, zeta=0.05),
         "fixed hub, k = 0.3, zeta = 0.02": Case(0.3, zeta=0.02),
         "fixed hub, k = 10, m_T = 2, zeta = 0.02": Case(10.0, m_T=2.0, zeta=0.02),
         "fixed hub, k = 30, zeta = 0.02": Case(30.0, zeta=0.02)}
PERIODS = 2.0
LARGE_K = 3.0      # above it: N up to 80 and no post-lock window (its periods are tens of tau long there)


def peak_curvature(case: Case, n: int, dt: float) -> tuple[float, float]:
    """max |q_i| N over the hinges and the deployment (the chain's peak curvature), and the
    hinge's place s_i = (i - 1/2) / N, at step ``dt`` (the one the engine ran with)."""
    ch = Chain.build(case, n, dt)
    S = States(ch)
    iq = [ch.qpos_index(f"q{j}") for j in range(1, n + 1)]
    state, it, peak, where = S.get(), ch.qpos_index("theta"), 0.0, 0
    while True:
        states = S.roll(state, 500)
        q = abs(states[:, S.qpos][:, iq])
        if q.max() * n > peak:
            peak, where = float(q.max()) * n, int(q.max(axis=0).argmax())
        state = states[-1]
        if ch.warnings():
            raise RuntimeError(f"MuJoCo warned {ch.warnings()} at N = {n}, dt = {dt:g}")
        if (states[:, S.qpos][:, it] >= math.pi / 2).any() or state[0] > 10:
            return peak, (where + 0.5) / n


def scalars(r):
    return (r.tau_D, r.w_lock, r.post_lock.M_R_peak if r.post_lock else math.nan)


def order(a, b, c):
    d1, d2 = abs(a - b), abs(b - c)
    return math.log2(d1 / d2) if d1 > 0 and d2 > 0 else math.nan


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="N up to 20 and one case")
    ap.add_argument("--case", default="", help="only the cases whose label contains this")
    args = ap.parse_args()
    cases = dict(list(CASES.items())[:1]) if args.quick else {k: c for k, c in CASES.items() if args.case in k}
    for label, case in cases.items():
        large = case.k > LARGE_K
        ns = (5, 10, 20) if args.quick else (10, 20, 40, 80) if large else (5, 10, 20, 40)
        periods = None if large else PERIODS
        t = time.perf_counter()
        ref = get_engine("exudyn", post_lock_periods=periods)(case)
        print(f"\n## {label}\n\nExudyn (models/accuracy.py, {ref.info.get('n_el')} elements): tau_D = {ref.tau_D:.6f} "
              f"+- {ref.errors.tau_D:.1e}, w_lock = {ref.w_lock:.6f} +- {ref.errors.w_lock:.1e}, M_R_peak = "
              f"{scalars(ref)[2]:.5f} +- {ref.errors.M_R_peak:.1e} ({time.perf_counter() - t:.1f} s)\n")
        print("| N | dt | tau_D | w_lock | M_R_peak | tau_D - Exudyn | w_lock - Exudyn | peak q_i N at s | seconds |")
        print("|---|---|---|---|---|---|---|---|---|")
        rows = {}
        for n in ns:
            r = MujocoEngine(n=n, post_lock_periods=periods)(case)
            rows[n] = scalars(r)
            kappa, s_peak = peak_curvature(case, n, r.info["dt"])
            print(f"| {n} | {r.info['dt']:.2e} | {r.tau_D:.6f} | {r.w_lock:.6f} | {rows[n][2]:.5f} | "
                  f"{r.tau_D - ref.tau_D:+.2e} | {r.w_lock - ref.w_lock:+.2e} | {kappa:.2f} at {s_peak:.3f} | "
                  f"{r.info['wall_time_s']:.1f} |")
        for i in range(len(ns) - 2):
            a, b, c = (rows[n] for n in ns[i:i + 3])
            print(f"\nobserved order N = {ns[i]}, {ns[i + 1]}, {ns[i + 2]}: tau_D {order(a[0], b[0], c[0]):.2f}, "
                  f"w_lock {order(a[1], b[1], c[1]):.2f}, M_R_peak {order(a[2], b[2], c[2]):.2f}")
        if args.quick:
            continue
        print("\n| N = 20, dt | tau_D | w_lock | M_R_peak | seconds |\n|---|---|---|---|---|")
        for dt in (1e-4, 5e-5, 2.5e-5):
            r = MujocoEngine(n=20, dt=dt, post_lock_periods=periods)(case)
            s = scalars(r)
            print(f"| {dt:.1e} | {s[0]:.9f} | {s[1]:.9f} | {s[2]:.6f} | {r.info['wall_time_s']:.1f} |")


if __name__ == "__main__":
    main()
