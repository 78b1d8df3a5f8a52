"""The grids and discretisations of a reproduce run: ``QUICK`` for the tests, ``FULL`` for the real run."""
from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass

import numpy as np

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


def plan_meta(plan: Plan) -> dict:
    """The plan as JSON-able data (inf written "inf"), for the tables' headers and the manifest."""
    return json.loads(json.dumps(asdict(plan), default=str).replace("Infinity", '"inf"'))


def plan_name(plan: Plan):
    """What names a plan in the manifest: "quick" or "full" (their grids are in the source, which
    the manifest hashes), else the plan's grids."""
    return "quick" if plan == QUICK else "full" if plan == FULL else plan_meta(plan)
