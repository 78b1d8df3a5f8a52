"""``boomdeploy reproduce``: the memo's figures 3-9 regenerated, its claims checked, what it left out.

Every number in the outputs is computed here.  The stages (``stages.STAGES``: figures 3-9, the
ritz level, the threshold map, the claims, the one-mode comparison, the drawing) are declared once;
the sweeps (figs 5-7, 9, the threshold maps) go through compare.sweep, cached under the output
folder, so a rerun or an interrupted run recomputes none of their points; the few single runs of
fig 8 and the one-mode comparison, whose histories are plotted, are kept pickled beside them.
``Plan`` fixes the grids and discretisations: ``QUICK`` for the tests, ``FULL`` for the real run.

    plan.py       Plan, QUICK, FULL            run.py        Run: sweeps, histories, figures, tables
    stages.py     STAGES, reproduce()          deployment.py figs 5-6      figs.py  figs 3-4, 7-9, ritz
    threshold.py  the threshold map (k*)       evidence.py   the typed records the claims read
    verdict.py    Claim, Cause, the registry   claims*.py    C1..C18, one function each
    errata.py     the errata's consequences    one_mode.py   the one-mode model against the full one
"""
from __future__ import annotations

from .deployment import deployment_data, do_figs56, fig9_exudyn, fragile_points
from .figs import RITZ_ZETA, do_fig3, do_fig4, do_fig7, do_fig8, do_fig9, do_ritz
from .plan import FULL, INF, QUICK, Plan, plan_name
from .run import Run
from .stages import STAGES, Stage, reproduce
from .threshold import BRACKET, CRITERIA, GUIDES, W_LARGE, beyond, do_threshold_map, threshold

__all__ = ["BRACKET", "CRITERIA", "FULL", "GUIDES", "INF", "Plan", "QUICK", "RITZ_ZETA", "Run", "STAGES", "Stage",
           "W_LARGE", "beyond", "deployment_data", "do_fig3", "do_fig4", "do_fig7", "do_fig8", "do_fig9", "do_figs56",
           "do_ritz", "do_threshold_map", "fig9_exudyn", "fragile_points", "plan_name", "reproduce", "threshold"]
