"""The threshold map: k* over (m_R, m_T) for f4, linear, ritz and Exudyn, by two definitions.

The memo gives none (its summary: "a threshold value ... beyond which boom deflections become
large", its text: the deployment time then "decreases rapidly"): k* is the smallest k at which
|w/L| at lock-up reaches W_LARGE (criterion "deflection", the onset the memo names), or at which
tau_D falls below half the rigid boom's tau_Dr(m_R, m_T) (criterion "deploy_time", the drop
completed); a blow-up counts as past both.  Found on a log-k scan and refined by bisection in log k.
"""
from __future__ import annotations

import math
from functools import partial

from ...case import Case
from ...reduced import closed_form as cf
from ...result import Failure, Status
from .. import figures
from ..engines import ExudynEngine, ReducedEngine
from ..records import SweepRecord
from .evidence import Thresholds
from .run import Run


W_LARGE = 0.25          # |w/L| at lock-up that counts as a large deflection


def beyond(criterion: str, record: SweepRecord, tau_Dr: float) -> bool:
    """Whether a point is past the threshold: its motion blew up, or (locked) its deflection at
    lock-up is large (criterion "deflection") or its deployment time has halved ("deploy_time")."""
    if record.status is Status.FAILED:
        return record.failure is Failure.BLOW_UP
    if not record.locked:
        return False
    if criterion == "deflection":
        return abs(record.w_lock) >= W_LARGE
    return record.tau_D < tau_Dr / 2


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
            brackets[(criterion, cell)] = (rs[i - 1].case.k, rs[i].case.k) if i else None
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


def do_threshold_map(run: Run) -> Thresholds:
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
    return Thresholds(maps, tuple(run.plan.map_scan), run.plan.map_bisections)
