"""Figs 5-6: tau_D and |w/L| at lock-up against k for the memo's five levels and the Exudyn band
(the spread over the plan's discretisations), with the reference table's answers."""
from __future__ import annotations

import math
from functools import partial

import numpy as np

from ...case import Case
from ...reduced.levels import MEMO as LEVELS5    # the memo's approximation levels (figs 5b, 6b)
from ...result import Concern
from .. import figures, reference
from ..engines import ExudynEngine, ReducedEngine
from .evidence import Band, Deployments
from .run import Run, by_k, value


def deployment_data(run: Run):
    """tau_D and w_lock on the k grid for the five levels and every Exudyn discretisation.  Where
    fig 9 needs a post-lock run (its k grid), that run gives the deployment too (the same steps up to
    lock-up, then the window): one run for both figures; a deployment-only run only where the
    post-lock window failed after lock-up."""
    cases = [Case(k) for k in run.plan.k_grid]
    both = [Case(k) for k in run.plan.k_moment if k in run.plan.k_grid]
    exudyn, post_lock = [ExudynEngine(n, dt, estimate=False) for n, dt in run.plan.exudyn], fig9_exudyn(run)
    run.progress.reserve(len(LEVELS5) * len(cases) + len(post_lock) * len(both)
                         + len(exudyn) * (len(cases) - len(both)))
    red = run.sweep([ReducedEngine(l) for l in LEVELS5], cases)
    post = run.sweep(post_lock, both)
    again = {r.case for r in post if not r.locked}
    exu = run.sweep(exudyn, [c for c in cases if c not in both or c in again])
    return red, [*exu, *(r for r in post if r.case not in again)]


def fig9_exudyn(run: Run) -> list:
    """The Exudyn engines of fig 9: every discretisation, deployment then the post-lock window."""
    return [ExudynEngine(n, dt, post_lock_periods=run.plan.post_lock_periods, estimate=False)
            for n, dt in run.plan.exudyn]


def discretisation(record) -> tuple | None:
    """(n_el, dtau) of an Exudyn record (its engine's options), None for other engines."""
    if record.engine.name != "exudyn":
        return None
    return record.engine.options["n_el"], record.engine.options["dtau"]


def fragile_points(red, exu, finest) -> dict[str, list[float]]:
    """{model: the k of the figs 5-6 grid whose first passage is fragile}, the reduced levels and
    Exudyn's finest discretisation (the claims read those)."""
    out: dict[str, list[float]] = {}
    for r in [*red, *(r for r in exu if discretisation(r) == tuple(finest))]:
        if Concern.FRAGILE_PASSAGE in r.concerns:
            out.setdefault(r.engine.name, []).append(r.case.k)
    return out


def band(records, discretisations, ks, name) -> Band:
    """One quantity over the Exudyn records of ``discretisations`` ((n_el, dtau); the last: the
    finest): its min and max over them at each k, and the finest's value."""
    index = {(discretisation(r), r.case.k): r for r in records if r.engine.name == "exudyn"}
    vals = np.array([[value(index.get((tuple(d), k)), name) for k in ks] for d in discretisations])
    with np.errstate(all="ignore"):
        lo = np.nanmin(vals, axis=0) if np.isfinite(vals).any() else vals[0]
        hi = np.nanmax(vals, axis=0) if np.isfinite(vals).any() else vals[0]
    return Band(np.array(ks), lo, hi, vals[-1])


def do_figs56(run: Run) -> Deployments:
    """Figs 5a-6b and their table; the evidence the claims read of them."""
    red, exu = deployment_data(run)
    ks = list(run.plan.k_grid)
    by = {m: by_k(red, m) for m in LEVELS5}
    col = lambda model, name: np.array([value(by[model].get(k), name) for k in ks])  # noqa: E731
    td = {m: col(m, "tau_D") for m in LEVELS5}
    w_signed = {m: col(m, "w_lock") for m in LEVELS5}
    wl = {m: np.abs(w) for m, w in w_signed.items()}
    band_t = band(exu, run.plan.exudyn, ks, "tau_D")
    band_w_signed = band(exu, run.plan.exudyn, ks, "w_lock")
    band_w = band_w_signed.magnitude()
    rig = (math.pi / 2, r"rigid boom, $\pi/2$")
    refs = [r for r in reference.load() if r.case == Case(r.case.k)]      # m_T = 1, fixed hub, undamped
    ref_points = {q: (np.array([r.case.k for r in refs]), np.array([abs(r.value(q)) for r in refs]),
                      np.array([getattr(r.errors, q) for r in refs])) for q in ("tau_D", "w_lock")}
    run.save(partial(figures.curves_vs_k, "Fig. 5a  Deployment time: exact, linear, $f_4$", r"$\tau_D$", ks,
                                 {m: td[m] for m in ("linear", "f4")}, band=band_t, hline=rig,
                                 points=ref_points["tau_D"]),
             "fig5a_tau_D", "Fig. 5a: tau_D against k, Exudyn (band: spread over the discretisations; circles: the "
             "reference table with its error bars) "
             "against the linear and f4 levels (m_T = 1, m_R = inf)")
    run.save(partial(figures.curves_vs_k, "Fig. 5b  Deployment time: levels $f_1$..$f_4$", r"$\tau_D$", ks,
                                 {m: td[m] for m in ("f1", "f2", "f3", "f4")}, hline=rig),
             "fig5b_tau_D_levels", "Fig. 5b: tau_D against k for f1..f4 (f1 missing where it blows up)")
    run.save(partial(figures.curves_vs_k, "Fig. 6a  Tip deflection at lock-up: exact, linear, $f_4$",
                     r"$|w/L|$ at $\tau_D$", ks, {m: wl[m] for m in ("linear", "f4")}, band=band_w,
                                 hline=(1.0, "w = L"), points=ref_points["w_lock"]), "fig6a_w_lock",
             "Fig. 6a: |w/L| at lock-up against k: Exudyn band, linear, f4")
    run.save(partial(figures.curves_vs_k, "Fig. 6b  Tip deflection at lock-up: levels $f_1$..$f_4$",
                     r"$|w/L|$ at $\tau_D$", ks, {m: wl[m] for m in ("f1", "f2", "f3", "f4")}, logy=True),
             "fig6b_w_lock_levels", "Fig. 6b: |w/L| at lock-up against k for f1..f4")
    rows = []
    for i, k in enumerate(ks):
        row = {"k": k}
        for m in LEVELS5:
            row[f"tau_D_{m}"], row[f"w_lock_{m}"] = td[m][i], w_signed[m][i]
        row["tau_D_exudyn"], row["tau_D_exudyn_lo"], row["tau_D_exudyn_hi"] = band_t.finest[i], band_t.lo[i], band_t.hi[i]
        row["w_lock_exudyn"] = band_w_signed.finest[i]
        row["abs_w_lock_exudyn_lo"], row["abs_w_lock_exudyn_hi"] = band_w.lo[i], band_w.hi[i]
        rows.append(row)
    run.table(rows, "figs5_6_data", "Data of figs 5 and 6 (m_T = 1, m_R = inf)",
              {"exudyn_discretisations": [list(x) for x in run.plan.exudyn]})
    return Deployments(np.array(ks), td, wl, band_t, band_w, fragile_points(red, exu, run.plan.exudyn[-1]))


