"""Models side by side: engines, matched histories, error tables, sweeps.

    from boomdeploy import Case
    from boomdeploy.compare import get_engine, compare_case, sweep

``compare_case`` runs one case on every engine and gives each engine's errors against the first
(the reference); ``sweep`` runs many points with a cache, a process pool or a Dask cluster;
``certify.certify`` judges an engine against the reference table (compare/reference.py).  Every
engine's result passes the result schema (compare/schema.py, docs/schema.md).
The names below but ``sweep`` are loaded on first use (as in boomdeploy.reduced), so a single run
through an engine does not pay for the matching of histories (compare/match.py, scipy.interpolate).
"""
from __future__ import annotations

from typing import TYPE_CHECKING

from ..lazy import lazy

if TYPE_CHECKING:
    from ..case import Case
    from ..result import Deployment
    from .engines import Engine
    from .match import PairErrors

# sweep is also the name of its submodule, and importing a submodule sets the package's attribute to
# the module: bound here, once, the function wins whoever imports compare.sweep later
from .sweep import SweepResult, sweep  # noqa: E402

_LAZY = {"Engine": ".engines", "ReducedEngine": ".engines", "ExudynEngine": ".engines", "Adapter": ".engines",
         "get_engine": ".engines", "safe_run": ".engines", "write_table": ".files", "matched": ".match",
         "pair_errors": ".match", "resample": ".match", "PairErrors": ".match", "to_frame": ".match"}

__all__ = ["Engine", "ReducedEngine", "ExudynEngine", "Adapter", "get_engine", "safe_run", "compare_case",
           "matched", "pair_errors", "PairErrors", "resample", "sweep", "SweepResult", "write_table", "to_frame"]


def compare_case(case: Case, engines: list[Engine]) -> tuple[list[Deployment], list[PairErrors]]:
    """Run ``case`` on every engine (each result checked against the schema); the errors of each
    engine against the first one (``to_frame(rows)`` makes a DataFrame of them)."""
    from .engines import safe_run
    from .match import pair_errors

    results = [safe_run(e, case) for e in engines]
    return results, [pair_errors(r, results[0]) for r in results[1:]]


__getattr__, __dir__ = lazy(__name__, _LAZY)
