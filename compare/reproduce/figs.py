"""Figs 3-4 and 7-9 of the memo and the ritz level's figure: each stage computes its data (closed
forms, cached sweeps, histories), queues its figures and writes its table."""
from __future__ import annotations

import math
from functools import partial

import numpy as np

from ...case import Case
from ...reduced import closed_form as cf
from .. import figures
from ..engines import ExudynEngine, ReducedEngine
from .deployment import band, fig9_exudyn
from .evidence import Damping, Moments, RigidTimes
from .run import Run, by_k, value


def do_fig3(run: Run):
    k = np.geomspace(0.01, 100, 200)
    w = np.array([cf.coupled_frequencies(Case(x)) for x in k])
    I = cf.Inertia.of(Case(1.0))
    w_star = math.sqrt(I.I_ww / (I.I_ww - I.I_tw**2))
    omega_w = np.array([cf.uncoupled_frequencies(Case(x))[2] for x in k])
    run.save(partial(figures.fig3, k, w[:, 0], w[:, 1], omega_w, w_star), "fig3_frequencies",
             "Fig. 3: omega_1, omega_2 of eq (9) against k (m_T = 1), with their limits")


def do_fig4(run: Run):
    tau = np.linspace(0, 2.2, 2000)
    thetas, tds = {}, {}
    for k in (0.1, 0.9):
        sol = cf.LinearSolution.of(Case(k))
        thetas[f"k = {k:g}"] = sol.theta(tau)
        tds[f"k = {k:g}"] = sol.tau_D()
    thetas["rigid boom"] = cf.rigid_theta(tau, 0.0)
    run.save(partial(figures.fig4, tau, thetas, tds), "fig4_theta_histories",
             "Fig. 4: theta(tau) of eq (10) for k = 0.1 and 0.9, and the rigid boom (m_T = 1, m_R = inf); "
             "dotted lines: lock-up")


def do_fig7(run: Run) -> RigidTimes:
    m_R = list(run.plan.m_R_grid)
    curves = {mt: [cf.rigid_lock(Case(1.0, m_T=mt, m_R=mr)).tau_D for mr in m_R] for mt in run.plan.m_T_fig7}
    rows = run.sweep([ReducedEngine("rigid-printed")],
                     [Case(1.0, m_T=mt, m_R=mr) for mt in run.plan.m_T_fig7 for mr in m_R])
    by_case = {r.case: r for r in rows}
    printed = {mt: [value(by_case[Case(1.0, m_T=mt, m_R=mr)], "tau_D") for mr in m_R] for mt in run.plan.m_T_fig7}
    run.save(partial(figures.fig7, m_R, curves, printed), "fig7_rigid_tau_D",
             "Fig. 7: rigid-boom tau_D against m_R for several m_T (derived eq 7 solid, printed dashed)")
    run.table([{"m_R": mr, "m_T": mt, "tau_D": curves[mt][i], "tau_D_printed_eq7": printed[mt][i]}
               for mt in run.plan.m_T_fig7 for i, mr in enumerate(m_R)], "fig7_data",
              "Data of fig 7: rigid tau_D (closed form of the derived eq 7) and eq 7 as printed", {})
    return RigidTimes(tuple(m_R), curves)


def do_fig8(run: Run) -> Damping:
    k, z = 0.16, 0.02
    n, dt = run.plan.exudyn[-1]
    f4, ex = ReducedEngine("f4"), ExudynEngine(n, dt, estimate=False)
    f4_0, f4_d, ex_0, ex_d = run.deployments([(f4, Case(k)), (f4, Case(k, zeta=z)), (ex, Case(k)),
                                              (ex, Case(k, zeta=z))])
    tau = np.linspace(0, cf.rigid_tau_D(z), 500)
    curves = [("rigid assumption, 2 % damping (exact)", tau, cf.rigid_theta(tau, z), {"color": "tab:gray", "ls": "--"}),
              ("flexible, undamped ($f_4$)", f4_0.histories.tau, f4_0.histories.theta, {"color": "tab:red"}),
              ("flexible, 2 % damping ($f_4$)", f4_d.histories.tau, f4_d.histories.theta, {"color": "tab:blue"}),
              ("flexible, undamped (Exudyn)", ex_0.histories.tau, ex_0.histories.theta,
               {"color": "k", "lw": 0.7, "alpha": 0.6}),
              ("flexible, 2 % damping (Exudyn)", ex_d.histories.tau, ex_d.histories.theta, {"color": "k", "ls": ":"})]
    run.save(partial(figures.histories, "Fig. 8  Effect of root damping, k = 0.16", curves), "fig8_damping",
             "Fig. 8: theta(tau) at k = 0.16 (m_T = 1, m_R = inf): rigid with 2 % damping, flexible "
             f"undamped and damped (f4 and Exudyn n_el = {n}, dtau = {dt:g})")
    return Damping.of({"f4": (f4_0, f4_d), "exudyn": (ex_0, ex_d)})


def do_fig9(run: Run) -> Moments:
    ks = list(run.plan.k_moment)
    p = run.plan.post_lock_periods
    engines = [ReducedEngine("f4", p), ReducedEngine("rigid", p), *fig9_exudyn(run)]
    rows = run.sweep(engines, [Case(k) for k in ks])
    f4_rows, rig_rows = by_k(rows, "f4"), by_k(rows, "rigid")
    f4 = np.array([value(f4_rows.get(k), "M_R_peak") for k in ks])
    rig = np.array([value(rig_rows.get(k), "M_R_peak") for k in ks])
    exu = band(rows, run.plan.exudyn, ks, "M_R_peak")
    run.save(partial(figures.curves_vs_k, f"Fig. 9  Peak root moment after lock-up ({p:g} periods)", r"$M_R / (EI/L)$",
                                 ks, {"f4": f4, "rigid": rig}, band=exu, logy=True),
             "fig9_root_moment", "Fig. 9: peak post-lock-up root moment against k: flexible deployment "
             "(f4, then modal eq 14; Exudyn band) and rigid deployment then flexible (dashed in the memo)")
    data = [{"k": k, "M_R_peak_f4": f4[i], "M_R_peak_rigid_deploy": rig[i], "M_R_peak_exudyn": exu.finest[i],
             "M_R_peak_exudyn_lo": exu.lo[i], "M_R_peak_exudyn_hi": exu.hi[i]} for i, k in enumerate(ks)]
    run.table(data, "fig9_data", "Data of fig 9 (m_T = 1, m_R = inf)", {"post_lock_periods": p})
    return Moments(np.array(ks), f4, rig, exu)


RITZ_ZETA = 0.02        # damped: the lock-up state converges (undamped first passages do not, docs/models.md)


def do_ritz(run: Run) -> None:
    """Beyond the memo: the ritz level's tau_D and |w_lock| against k for several N, with the
    Exudyn band (m_T = 1, m_R = inf, zeta = RITZ_ZETA)."""
    ks = list(run.plan.k_ritz)
    cases = [Case(k, zeta=RITZ_ZETA) for k in ks]
    ritz = [ReducedEngine("ritz", modes=N) for N in run.plan.ritz_modes]
    exu = [ExudynEngine(n, dt, estimate=False) for n, dt in run.plan.exudyn]
    rows = run.sweep(ritz + exu, cases)
    data = {q: {e.modes: np.array([value(by_k(rows, e.name).get(k), q) for k in ks]) for e in ritz}
            for q in ("tau_D", "w_lock")}
    band_t = band(rows, run.plan.exudyn, ks, "tau_D")
    bw = band(rows, run.plan.exudyn, ks, "w_lock")
    band_w = bw.magnitude()
    label = lambda N: f"ritz, N = {N}"   # noqa: E731
    run.save(partial(figures.curves_vs_k, rf"ritz level: deployment time, $\zeta$ = {RITZ_ZETA:g}", r"$\tau_D$", ks,
                                 {label(N): y for N, y in data["tau_D"].items()}, band=band_t),
             "ritz_tau_D", f"Beyond the memo: tau_D against k of the ritz level for N = "
             f"{', '.join(map(str, run.plan.ritz_modes))} and the Exudyn band (m_T = 1, m_R = inf, zeta = {RITZ_ZETA:g})")
    run.save(partial(figures.curves_vs_k, rf"ritz level: tip deflection at lock-up, $\zeta$ = {RITZ_ZETA:g}",
                                 r"$|w/L|$ at $\tau_D$", ks, {label(N): np.abs(y) for N, y in data["w_lock"].items()},
                                 band=band_w, logy=True),
             "ritz_w_lock", "Beyond the memo: |w/L| at lock-up against k of the ritz level for several N and "
             "the Exudyn band")
    table = []
    for i, k in enumerate(ks):
        row = {"k": k, "tau_D_exudyn": band_t.finest[i], "tau_D_exudyn_lo": band_t.lo[i],
               "tau_D_exudyn_hi": band_t.hi[i], "w_lock_exudyn": bw.finest[i]}
        for N in run.plan.ritz_modes:
            row[f"tau_D_ritz{N}"], row[f"w_lock_ritz{N}"] = data["tau_D"][N][i], data["w_lock"][N][i]
        table.append(row)
    run.table(table, "ritz_data", f"ritz level against Exudyn, zeta = {RITZ_ZETA:g} (m_T = 1, m_R = inf)",
              {"exudyn_discretisations": [list(x) for x in run.plan.exudyn], "ritz_modes": list(run.plan.ritz_modes)})
