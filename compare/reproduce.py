"""``boomdeploy reproduce``: the memo's figures 3-9 regenerated, its claims checked, what it left out.

Every number in the outputs is computed here.  The sweeps (figs 5-7, 9, the threshold maps) go
through compare.sweep, cached under the output folder, so a rerun or an interrupted run
recomputes none of their points; the few single runs of fig 8 and the one-mode comparison, whose
histories are plotted, are recomputed (seconds).  ``Plan`` fixes the
grids and discretisations: ``QUICK`` for the tests, ``FULL`` for the real run.

Definitions used for the threshold (the memo gives none; its summary says "a threshold value ...
beyond which boom deflections become large", its text that the deployment time then "decreases
rapidly"): k* is the smallest k at which |w/L| at lock-up reaches 0.25 (criterion "deflection",
the onset the memo names), or at which tau_D falls below half the rigid boom's tau_Dr(m_R, m_T)
(criterion "deploy_time", the drop completed); a blow-up counts as past both.  Found on a log-k
scan and refined by bisection in log k.
"""
from __future__ import annotations

from functools import partial

import hashlib
import json
import math
import os
import pickle
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from ..case import Case
from ..provenance import stamp
from ..result import Concern, Failure
from ..reduced import closed_form as cf
from ..reduced.levels import MEMO as LEVELS5    # the memo's approximation levels (figs 5b, 6b)
from .engines import ExudynEngine, ReducedEngine, safe_run
from .files import atomic_write, write_table
from .progress import Progress
from ..cost import check_workers
from .sweep import Point, kill_workers, start_pool, sweep
from . import figures, manifest, reference

INF = math.inf


@dataclass(frozen=True)
class Plan:
    """Grids and discretisations of one reproduce run."""

    k_grid: tuple                 # figs 5, 6 (m_T = 1, m_R = inf)
    k_moment: tuple               # fig 9, below the threshold (on k_grid: its runs give figs 5-6 too)
    exudyn: tuple                 # (n_el, dtau) discretisations: the band; the last is the finest
    m_R_grid: tuple               # fig 7
    m_T_fig7: tuple
    map_m_R: tuple                # threshold map
    map_m_T: tuple
    map_scan: tuple               # k scan of the threshold search
    map_bisections: int
    exudyn_map: tuple             # (n_el, dtau) of the Exudyn threshold map
    k_ritz: tuple = ()            # the ritz level's convergence figure (zeta = RITZ_ZETA)
    ritz_modes: tuple = ()        # its N
    post_lock_periods: float = 2.0
    large_k: float = 1e4          # "k -> infinity" of the reduced limits


def _geom(a, b, n):
    return tuple(float(x) for x in np.geomspace(a, b, n))


QUICK = Plan(k_grid=_geom(0.01, 100, 9), k_moment=_geom(0.01, 100, 9)[:5:2], exudyn=((4, 2e-3), (8, 2e-3)),
             m_R_grid=_geom(0.01, 100, 9), m_T_fig7=(0.0, 1.0), map_m_R=(1.0, INF), map_m_T=(1.0,),
             map_scan=_geom(0.1, 100, 7), map_bisections=2, exudyn_map=(4, 2e-3),
             k_ritz=_geom(0.1, 10, 3), ritz_modes=(1, 4))
FULL = Plan(k_grid=_geom(0.01, 100, 49), k_moment=_geom(0.01, 100, 49)[:25:2],
            exudyn=((8, 1e-3), (16, 1e-3), (16, 5e-4), (32, 5e-4)),
            m_R_grid=_geom(0.01, 100, 41), m_T_fig7=(0.0, 0.25, 1.0, 4.0),
            map_m_R=(0.1, 0.3, 1.0, 3.0, 10.0, INF), map_m_T=(0.0, 0.3, 1.0, 3.0),
            map_scan=_geom(0.05, 100, 23), map_bisections=6, exudyn_map=(8, 1e-3),
            k_ritz=_geom(0.01, 100, 17), ritz_modes=(1, 2, 4, 8))


@dataclass
class Run:
    """Where the outputs go and how the sweeps run."""

    out: Path
    plan: Plan
    workers: int | None = None
    progress: Progress = field(default_factory=lambda: Progress(enabled=False))
    files: list = field(default_factory=list)
    figures: list = field(default_factory=list)     # queued: (name, drawing), see ``save``
    _pool: ProcessPoolExecutor | None = field(default=None, init=False, repr=False)

    @property
    def n_workers(self) -> int:
        return self.workers or os.cpu_count() or 1

    @property
    def pool(self) -> ProcessPoolExecutor | None:
        """The run's process pool (None with one worker), made on first use and kept for all its
        sweeps, histories and figures: each worker loads a compiled level (numba's cache, ~0.4 s)
        or a library once in the run, not once a sweep (the threshold map's bisection rounds are
        ~50 sweeps)."""
        if self._pool is None and self.n_workers > 1:
            self._pool = start_pool(self.n_workers)
        return self._pool

    def __enter__(self):
        return self

    def __exit__(self, kind, *_):
        """End the pool: at once on an error or Ctrl-C (the finished points are in the cache)."""
        if self._pool is not None:
            if kind is None:
                self._pool.shutdown()
            else:
                kill_workers(self._pool)
            self._pool = None

    def sweep(self, engines, cases):
        """The rows of a cached sweep, counted in the current stage of the run's progress; the plan is
        the project's own and fixed (its cost is measured in docs/reproduce.md), so the cost guard,
        which keeps a user's grid from starting work they did not mean, is lifted."""
        return sweep(engines, cases, cache_dir=self.out / "cache", workers=self.n_workers,
                     progress=self.progress, pool=self.pool, allow_expensive=True).rows

    def deployments(self, pairs) -> list:
        """Whole Deployments (histories included) of (engine, case) pairs, for the figures that plot
        histories: computed in the pool, kept pickled in cache/runs/ under the sweep's point key (a
        file that does not load is computed again)."""
        folder = self.out / "cache" / "runs"
        folder.mkdir(parents=True, exist_ok=True)
        points = [Point(e, c) for e, c in pairs]
        got = {}
        for p in points:
            try:
                got[p.key] = pickle.loads((folder / f"{p.key}.pkl").read_bytes())
            except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ValueError):
                pass
        todo = list({p.key: p for p in points if p.key not in got}.values())
        if todo and self.pool is not None:
            results = list(self.pool.map(_deployment, todo))
        else:
            results = [_deployment(p) for p in todo]
        for p, r in zip(todo, results):
            atomic_write(folder / f"{p.key}.pkl", pickle.dumps(r))
            got[p.key] = r
        return [got[p.key] for p in points]

    def save(self, draw, name: str, caption: str):
        """Queue a figure: ``draw()`` (a partial of a compare.figures function) makes it; ``render``
        draws the queue in the pool."""
        self.figures.append((name, draw))
        self.files.append(("figure", name, caption))

    def render(self):
        """Write the queued figures (PNG and PDF) in a process pool, each one only when its drawing
        (function and data, pickled, with the source's hash) differs from the one that made the files
        there (its digest beside them in cache/figures/): a warm rerun draws none."""
        folder = self.out / "cache" / "figures"
        folder.mkdir(parents=True, exist_ok=True)
        source = stamp()["source"]
        todo = []
        for name, draw in self.figures:
            digest = hashlib.sha256(pickle.dumps((source, draw))).hexdigest()
            made = folder / f"{name}.sha256"
            if not (made.exists() and made.read_text() == digest and
                    all((self.out / f"{name}.{ext}").exists() for ext in ("png", "pdf"))):
                todo.append((self.out, name, draw, digest))
        self.figures = []
        if todo and self.pool is not None:
            for fut in as_completed([self.pool.submit(_render, *job) for job in todo]):
                fut.result()
        else:
            for job in todo:
                _render(*job)

    def table(self, rows, name: str, caption: str, meta: dict):
        for ext in ("csv", "md"):
            write_table(self.out / f"{name}.{ext}", rows, {"plan": _plan_meta(self.plan), **meta}, caption)
        self.files.append(("table", name, caption))


def _deployment(point: Point):
    return safe_run(point.engine, point.case)


def _render(out: Path, name: str, draw, digest: str) -> None:
    """Draw one figure into ``out`` (PNG and PDF), then record the digest of its drawing.  The
    figure is a plain matplotlib Figure (compare.figures): no pyplot, no backend, nothing to close."""
    fig = draw()
    for ext in ("png", "pdf"):
        fig.savefig(out / f"{name}.{ext}", dpi=150, bbox_inches="tight",
                    metadata={"Creator": f"boomdeploy {stamp()['boomdeploy']}"})
    atomic_write(out / "cache" / "figures" / f"{name}.sha256", digest)


def _plan_meta(plan: Plan) -> dict:
    return json.loads(json.dumps(asdict(plan), default=str).replace("Infinity", '"inf"'))


def _by(rows, model, key="k"):
    """{key value: row} of one model's rows."""
    return {r[key]: r for r in rows if r["model"] == model}


def _val(row, name):
    v = row.get(name) if row else None
    return math.nan if v is None or row.get("status") != "locked" else float(v)


# ------------------------------------------------------------------------------------ figures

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
    again = {Case(r["k"]) for r in post if r["status"] != "locked"}
    exu = run.sweep(exudyn, [c for c in cases if c not in both or c in again])
    return red, [*exu, *(r for r in post if Case(r["k"]) not in again)]


def fig9_exudyn(run: Run) -> list:
    """The Exudyn engines of fig 9: every discretisation, deployment then the post-lock window."""
    return [ExudynEngine(n, dt, post_lock_periods=run.plan.post_lock_periods, estimate=False)
            for n, dt in run.plan.exudyn]


def _discretisation(row) -> tuple | None:
    """(n_el, dtau) of an Exudyn row, None for other engines."""
    if row["model"] != "exudyn":
        return None
    options = json.loads(row["engine_key"])["options"]
    return options["n_el"], options["dtau"]


def fragile_points(red, exu, finest) -> dict[str, list[float]]:
    """{model: the k of the figs 5-6 grid whose first passage is fragile}, the reduced levels and
    Exudyn's finest discretisation (the claims read those)."""
    out: dict[str, list[float]] = {}
    for r in [*red, *(r for r in exu if _discretisation(r) == tuple(finest))]:
        if Concern.FRAGILE_PASSAGE.value in r.get("warning_kinds", "").split(";"):
            out.setdefault(r["model"], []).append(r["k"])
    return out


def _band(rows, discretisations, ks, name):
    """(k, min, max, last) of one quantity over the Exudyn rows of ``discretisations`` ((n_el, dtau);
    the last: the finest)."""
    index = {(_discretisation(r), r["k"]): r for r in rows if r["model"] == "exudyn"}
    vals = np.array([[_val(index.get((tuple(d), k)), name) for k in ks] for d in discretisations])
    with np.errstate(all="ignore"):
        lo = np.nanmin(vals, axis=0) if np.isfinite(vals).any() else vals[0]
        hi = np.nanmax(vals, axis=0) if np.isfinite(vals).any() else vals[0]
    return np.array(ks), lo, hi, vals[-1]


def do_figs56(run: Run, red, exu):
    ks = list(run.plan.k_grid)
    by = {m: _by(red, m) for m in LEVELS5}
    col = lambda model, name: np.array([_val(by[model].get(k), name) for k in ks])  # noqa: E731
    td = {m: col(m, "tau_D") for m in LEVELS5}
    w_signed = {m: col(m, "w_lock") for m in LEVELS5}
    wl = {m: np.abs(w) for m, w in w_signed.items()}
    band_t = _band(exu, run.plan.exudyn, ks, "tau_D")
    band_w_signed = _band(exu, run.plan.exudyn, ks, "w_lock")
    band_w = (band_w_signed[0], *np.sort(np.abs(np.array(band_w_signed[1:3])), axis=0), np.abs(band_w_signed[3]))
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
    w_exudyn = band_w_signed[3]
    rows = []
    for i, k in enumerate(ks):
        row = {"k": k}
        for m in LEVELS5:
            row[f"tau_D_{m}"], row[f"w_lock_{m}"] = td[m][i], w_signed[m][i]
        row["tau_D_exudyn"], row["tau_D_exudyn_lo"], row["tau_D_exudyn_hi"] = band_t[3][i], band_t[1][i], band_t[2][i]
        row["w_lock_exudyn"] = w_exudyn[i]
        row["abs_w_lock_exudyn_lo"], row["abs_w_lock_exudyn_hi"] = band_w[1][i], band_w[2][i]
        rows.append(row)
    run.table(rows, "figs5_6_data", "Data of figs 5 and 6 (m_T = 1, m_R = inf)",
              {"exudyn_discretisations": [list(x) for x in run.plan.exudyn]})
    return td, wl, band_t, band_w


def do_fig7(run: Run):
    m_R = list(run.plan.m_R_grid)
    curves = {mt: [cf.rigid_lock(Case(1.0, m_T=mt, m_R=mr)).tau_D for mr in m_R] for mt in run.plan.m_T_fig7}
    rows = run.sweep([ReducedEngine("rigid-printed")],
                     [Case(1.0, m_T=mt, m_R=mr) for mt in run.plan.m_T_fig7 for mr in m_R])
    printed = {mt: [next(_val(r, "tau_D") for r in rows if r["m_T"] == mt and r["m_R"] == mr) for mr in m_R]
               for mt in run.plan.m_T_fig7}
    run.save(partial(figures.fig7, m_R, curves, printed), "fig7_rigid_tau_D",
             "Fig. 7: rigid-boom tau_D against m_R for several m_T (derived eq 7 solid, printed dashed)")
    run.table([{"m_R": mr, "m_T": mt, "tau_D": curves[mt][i], "tau_D_printed_eq7": printed[mt][i]}
               for mt in run.plan.m_T_fig7 for i, mr in enumerate(m_R)], "fig7_data",
              "Data of fig 7: rigid tau_D (closed form of the derived eq 7) and eq 7 as printed", {})
    return curves, printed


def do_fig8(run: Run):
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
    return {"f4_0": f4_0, "f4_d": f4_d, "ex_0": ex_0, "ex_d": ex_d}


def do_fig9(run: Run):
    ks = list(run.plan.k_moment)
    p = run.plan.post_lock_periods
    engines = [ReducedEngine("f4", p), ReducedEngine("rigid", p), *fig9_exudyn(run)]
    rows = run.sweep(engines, [Case(k) for k in ks])
    f4_rows, rig_rows = _by(rows, "f4"), _by(rows, "rigid")
    f4 = np.array([_val(f4_rows.get(k), "M_R_peak") for k in ks])
    rig = np.array([_val(rig_rows.get(k), "M_R_peak") for k in ks])
    band = _band(rows, run.plan.exudyn, ks, "M_R_peak")
    run.save(partial(figures.curves_vs_k, f"Fig. 9  Peak root moment after lock-up ({p:g} periods)", r"$M_R / (EI/L)$",
                                 ks, {"f4": f4, "rigid": rig}, band=band, logy=True),
             "fig9_root_moment", "Fig. 9: peak post-lock-up root moment against k: flexible deployment "
             "(f4, then modal eq 14; Exudyn band) and rigid deployment then flexible (dashed in the memo)")
    data = [{"k": k, "M_R_peak_f4": f4[i], "M_R_peak_rigid_deploy": rig[i], "M_R_peak_exudyn": band[3][i],
             "M_R_peak_exudyn_lo": band[1][i], "M_R_peak_exudyn_hi": band[2][i]} for i, k in enumerate(ks)]
    run.table(data, "fig9_data", "Data of fig 9 (m_T = 1, m_R = inf)", {"post_lock_periods": p})
    return ks, f4, rig, band


RITZ_ZETA = 0.02        # damped: the lock-up state converges (undamped first passages do not, docs/models.md)


def do_ritz(run: Run):
    """Beyond the memo: the ritz level's tau_D and |w_lock| against k for several N, with the
    Exudyn band (m_T = 1, m_R = inf, zeta = RITZ_ZETA)."""
    ks = list(run.plan.k_ritz)
    cases = [Case(k, zeta=RITZ_ZETA) for k in ks]
    ritz = [ReducedEngine("ritz", modes=N) for N in run.plan.ritz_modes]
    exu = [ExudynEngine(n, dt, estimate=False) for n, dt in run.plan.exudyn]
    rows = run.sweep(ritz + exu, cases)
    data = {q: {e.modes: np.array([_val(_by(rows, e.name).get(k), q) for k in ks]) for e in ritz}
            for q in ("tau_D", "w_lock")}
    band_t = _band(rows, run.plan.exudyn, ks, "tau_D")
    bw = _band(rows, run.plan.exudyn, ks, "w_lock")
    band_w = (bw[0], *np.sort(np.abs(np.array(bw[1:3])), axis=0), np.abs(bw[3]))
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
        row = {"k": k, "tau_D_exudyn": band_t[3][i], "tau_D_exudyn_lo": band_t[1][i], "tau_D_exudyn_hi": band_t[2][i],
               "w_lock_exudyn": bw[3][i]}
        for N in run.plan.ritz_modes:
            row[f"tau_D_ritz{N}"], row[f"w_lock_ritz{N}"] = data["tau_D"][N][i], data["w_lock"][N][i]
        table.append(row)
    run.table(table, "ritz_data", f"ritz level against Exudyn, zeta = {RITZ_ZETA:g} (m_T = 1, m_R = inf)",
              {"exudyn_discretisations": [list(x) for x in run.plan.exudyn], "ritz_modes": list(run.plan.ritz_modes)})
    return data, band_t


# ------------------------------------------------------------------------------ threshold map

W_LARGE = 0.25          # |w/L| at lock-up that counts as a large deflection


def beyond(criterion: str, row: dict, tau_Dr: float) -> bool:
    """Whether a point is past the threshold: its motion blew up, or (locked) its deflection at
    lock-up is large (criterion "deflection") or its deployment time has halved ("deploy_time")."""
    if row["status"] == "failed":
        return row.get("failure") == Failure.BLOW_UP.value
    if row["status"] != "locked":
        return False
    if criterion == "deflection":
        return abs(row["w_lock"]) >= W_LARGE
    return row["tau_D"] < tau_Dr / 2


CRITERIA = {"deflection": f"smallest k with |w/L| at lock-up >= {W_LARGE} (or a blow-up)",
            "deploy_time": "smallest k with tau_D < tau_Dr(m_R, m_T)/2 (or a blow-up)"}


GUIDES = {"ritz": ("f4", "linear"), "exudyn": ("f4", "linear", "ritz")}   # whose k* bracket whose scan
BRACKET = 2.0           # the scan of a costly engine spans its guides' k* within this factor either side


def _window(scan, guides, cell) -> list[float]:
    """The scan points of one cell for a costly engine: those within BRACKET of the k* the
    guides (cheaper engines' maps, every criterion) found there, and the scan point just below
    them, which must not be past the threshold (else ``threshold`` scans the rest below).  The
    whole scan where a guide found no k* (nan) or there are no guides."""
    ks = [m[cell] for m in guides]
    if not ks or not all(math.isfinite(k) for k in ks):
        return list(scan)
    lo, hi = min(ks) / BRACKET, max(ks) * BRACKET
    i = max(0, next((j for j, k in enumerate(scan) if k >= lo), len(scan)) - 1)
    j = next((j for j, k in enumerate(scan) if k > hi), len(scan))
    return list(scan[i:max(j, i + 2)])


def threshold(run: Run, make_engine, cells, guides=()) -> dict:
    """{criterion: {(m_R, m_T): k*}} for one engine family: per criterion, the first point of the
    log-k scan past the threshold, refined by bisection in log k against its predecessor.  nan where
    no scan point is past it, or the first one already is (then k* lies below the scan).  tau_D and
    |w_lock| are not monotone in k (first passage): k* is the first crossing the scan finds.  The
    scan is run once and shared by the criteria.  guides: maps of cheaper engines ({cell: k*}); the
    scan then covers only the window around their k* (``_window``), widened to the whole scan below
    it where its lowest point is already past, and above it where no point is: a crossing below a
    window whose lowest point is not past is not looked for."""
    scan = list(run.plan.map_scan)
    windows = {c: _window(scan, guides, c) for c in cells}
    tr = {c: cf.rigid_lock(Case(1.0, m_T=c[1], m_R=c[0])).tau_D for c in cells}
    engine = make_engine()

    def rows_of(ks_of):
        pts = [(c, k) for c in cells for k in ks_of[c]]
        rs = run.sweep([engine], [Case(k, m_T=c[1], m_R=c[0]) for c, k in pts])
        return {pt: r for pt, r in zip(pts, rs)}

    run.progress.detail(f"{engine.name}: scan")
    got = rows_of(windows)
    for _ in range(2):      # widen a window where its lowest point is past, or where no point is
        more = {}
        for c, ks in windows.items():
            past = [any(beyond(crit, got[(c, k)], tr[c]) for crit in CRITERIA) for k in ks]
            if past[0] and ks[0] > scan[0]:
                more[c] = [k for k in scan if k < ks[0]]
            elif not all(any(beyond(crit, got[(c, k)], tr[c]) for k in ks) for crit in CRITERIA) and ks[-1] < scan[-1]:
                more[c] = [k for k in scan if k > ks[-1]]
        if not more:
            break
        got.update(rows_of({c: more.get(c, []) for c in cells}))
        windows = {c: sorted(set(windows[c]) | set(more.get(c, []))) for c in cells}
    brackets = {}                       # {(criterion, cell): (k not past, k past) or None}
    for criterion in CRITERIA:
        for cell in cells:
            rs = [got[(cell, k)] for k in windows[cell]]
            i = next((j for j, r in enumerate(rs) if beyond(criterion, r, tr[cell])), None)
            brackets[(criterion, cell)] = (rs[i - 1]["k"], rs[i]["k"]) if i else None
    for i in range(run.plan.map_bisections):     # both criteria's brackets in one sweep a round
        mids = {key: math.sqrt(br[0] * br[1]) for key, br in brackets.items() if br}
        if not mids:
            break
        run.progress.detail(f"{engine.name}: bisection {i + 1} of {run.plan.map_bisections}")
        rs = run.sweep([engine], [Case(m, m_T=c[1], m_R=c[0]) for (_, c), m in mids.items()])
        for ((criterion, c), m), r in zip(mids.items(), rs):
            a, b = brackets[(criterion, c)]
            brackets[(criterion, c)] = (a, m) if beyond(criterion, r, tr[c]) else (m, b)
    return {criterion: {c: math.nan if (br := brackets[(criterion, c)]) is None else math.sqrt(br[0] * br[1])
                        for c in cells} for criterion in CRITERIA}


def do_threshold_map(run: Run):
    cells = [(mr, mt) for mt in run.plan.map_m_T for mr in run.plan.map_m_R]
    n, dt = run.plan.exudyn_map
    engines = {"f4": lambda: ReducedEngine("f4"), "linear": lambda: ReducedEngine("linear"),
               "ritz": lambda: ReducedEngine("ritz"), "exudyn": lambda: ExudynEngine(n, dt, estimate=False)}
    maps = {}
    for name, make in engines.items():     # cheap first: their k* guide the costly engines' scans
        guides = [m for (other, _), m in maps.items() if other in GUIDES.get(name, ())]
        maps.update({(name, crit): m for crit, m in threshold(run, make, cells, guides).items()})
    for (name, crit), m in maps.items():
        grid = [[m[(mr, mt)] for mr in run.plan.map_m_R] for mt in run.plan.map_m_T]
        label = f"Exudyn n_el = {n}, dtau = {dt:g}" if name == "exudyn" else name
        run.save(partial(figures.threshold_map, run.plan.map_m_R, run.plan.map_m_T, grid,
                                       f"Threshold $k^*$ by {crit.replace('_', ' ')} ({label})"),
                 f"threshold_map_{name}_{crit}", f"Threshold k* over (m_R, m_T), {label}: {CRITERIA[crit]}")
    rows = [{"m_R": mr, "m_T": mt, **{f"k_star_{name}_{crit}": m[(mr, mt)] for (name, crit), m in maps.items()},
             "tau_Dr": cf.rigid_lock(Case(1.0, m_T=mt, m_R=mr)).tau_D} for (mr, mt) in cells]
    run.table(rows, "threshold_map", "Threshold k* over the mass ratios",
              {"definitions": CRITERIA, "exudyn": [n, dt],
               "search": f"log-k scan (ritz, Exudyn: the points within {BRACKET:g}x of the k* of {GUIDES}), "
                         "then bisection in log k"})
    return maps


# ------------------------------------------------------------------------------------- driver

def reproduce(out: str | Path, plan: Plan = FULL, *, workers: int | None = None, progress: bool = True) -> Path:
    """Regenerate everything into ``out``; returns the path of the index page.  ``progress``: show
    the stage being computed, its runs done of all and the time left on stderr (compare/progress.py).
    When ``out`` holds the files of a finished run of this plan by this source and these libraries,
    unchanged (compare/manifest.py), nothing is recomputed or rewritten."""
    from .claims import claims, errata_consequences, one_mode_vs_full

    if workers is not None:
        check_workers("workers", workers)
    done = manifest.fresh(out, plan_name(plan))
    if done is not None:
        return done
    t0 = time.perf_counter()
    run = Run(Path(out), plan, workers, Progress(stages=10, enabled=progress))
    run.out.mkdir(parents=True, exist_ok=True)
    stage = run.progress.stage
    with run, run.progress:
        stage("figs 3-4: frequencies and linear theta histories")
        do_fig3(run)
        do_fig4(run)
        stage("figs 5-6: deployments of the 5 levels and the Exudyn meshes over k")
        red, exu = deployment_data(run)
        d56 = do_figs56(run, red, exu)
        stage("fig 7: rigid deployment time over m_R")
        d7 = do_fig7(run)
        stage("fig 8: root damping (f4 and Exudyn histories)")
        d8 = do_fig8(run)
        stage("fig 9: peak root moment after lock-up")
        d9 = do_fig9(run)
        stage("ritz: tau_D and w_lock against k for several N, with the Exudyn band")
        do_ritz(run)
        stage("threshold map: k* over (m_R, m_T) for f4, linear, ritz and Exudyn", open_ended=True)
        maps = do_threshold_map(run)
        stage("claims report and errata consequences")
        rows = claims(run, d56, d7, d8, d9, maps, fragile_points(red, exu, run.plan.exudyn[-1]))
        run.table([c.row() for c in rows], "claims", "The memo's claims checked", {})
        run.table(errata_consequences(), "errata_consequences", "Errata: numerical consequences (docs/errata.md)",
                  {})
        stage("one mode against the full model")
        one_mode_vs_full(run)
        stage(f"figures: drawing {len(run.figures)} (those whose data changed)")
        run.render()
    elapsed = time.perf_counter() - t0
    index = run.out / "index.md"
    atomic_write(index, _index(run, rows, elapsed))
    manifest.write(run.out, plan_name(plan), ["index.md", *(f"{name}.{ext}" for kind, name, _ in run.files
                                                            for ext in (("png", "pdf") if kind == "figure" else ("csv", "md")))])
    return index


def plan_name(plan: Plan):
    """What names a plan in the manifest: "quick" or "full" (their grids are in the source, which
    the manifest hashes), else the plan's grids."""
    return "quick" if plan == QUICK else "full" if plan == FULL else _plan_meta(plan)


def _index(run: Run, claim_rows, elapsed) -> str:
    lines = ["# NASA TM-87617 reproduced by boomdeploy", "",
             f"Made by boomdeploy {stamp()['boomdeploy']} (exudyn {stamp()['exudyn']}, numpy {stamp()['numpy']}, "
             f"scipy {stamp()['scipy']}) in {elapsed:.0f} s; plan: "
             f"{'quick' if run.plan == QUICK else 'full' if run.plan == FULL else 'custom'}.", "",
             "## Claims", "",
             "Each claim that does not agree gives its cause: the memo is wrong (with its erratum of "
             "docs/errata.md, or the numbers), or the model cannot reach the claim (and why).", "",
             "| claim | verdict | cause |", "|---|---|---|"]
    cell = lambda text: str(text).replace("|", "\\|")     # noqa: E731  (|w/L| inside a table cell)
    lines += [f"| {c.id}: {cell(c.claim)} | {c.verdict.value}"
              + (f" (warning: {cell(c.warnings)})" if c.warnings else "") + f" | {cell(c.cause or '')} |"
              for c in claim_rows]
    lines += ["", "Details: [claims.md](claims.md), [claims.csv](claims.csv).", "", "## Figures and tables", ""]
    for kind, name, caption in run.files:
        if kind == "figure":
            lines += [f"### {caption}", "", f"![{name}]({name}.png)", "", f"[PNG]({name}.png) · [PDF]({name}.pdf)", ""]
        else:
            lines += [f"- {caption}: [{name}.md]({name}.md), [{name}.csv]({name}.csv)"]
    return "\n".join(lines) + "\n"
