"""Models side by side: engines, matched histories, error tables, sweeps.

    from boomdeploy import Case
    from boomdeploy.compare import get_engine, compare_case, sweep

``compare_case`` runs one case on every engine and gives each engine's errors against the first
(the reference); ``sweep`` runs many points with a cache, a process pool or a Dask cluster;
``certify.certify`` judges an engine against the reference table (compare/reference.py).  Every
engine's result passes the result schema (compare/schema.py, docs/schema.md).
The matching of histories (compare/match.py, scipy.interpolate) is loaded on first use, so a
single run through an engine does not pay for it.
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from ..case import Case
from ..result import Deployment
from .engines import Adapter, Engine, ExudynEngine, ReducedEngine, get_engine, safe_run
from .files import write_table
from .sweep import SweepResult, sweep

if TYPE_CHECKING:
    from .match import PairErrors

_MATCH = ("matched", "pair_errors", "resample", "PairErrors", "to_frame")

__all__ = ["Engine", "ReducedEngine", "ExudynEngine", "Adapter", "get_engine", "safe_run", "compare_case",
           "matched", "pair_errors", "PairErrors", "resample", "sweep", "SweepResult", "write_table", "to_frame"]


def compare_case(case: Case, engines: list[Engine]) -> tuple[list[Deployment], list[PairErrors]]:
    """Run ``case`` on every engine (each result checked against the schema); the errors of each
    engine against the first one (``to_frame(rows)`` makes a DataFrame of them)."""
    from .match import pair_errors

    results = [safe_run(e, case) for e in engines]
    return results, [pair_errors(r, results[0]) for r in results[1:]]


def __getattr__(name: str):
    if name in _MATCH:
        from . import match

        return getattr(match, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
