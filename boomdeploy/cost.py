"""The cost guard: one estimate of what a point costs, one budget for a point and for a command.

Every engine that can tell (``engine.cost(case) -> Cost``) estimates the CPU seconds of one
deployment from its own step count (the reduced levels from their fastest mode, Exudyn from its
element-steps, MuJoCo from its hinges and RK4 step); a command adds up its points.  A point
beyond POINT_BUDGET, or a command beyond COMMAND_BUDGET, is refused before anything runs, with
the estimate, unless ``allow_expensive`` (CLI: ``--allow-expensive``).  What an engine cannot do
at all (more steps than its solver takes or counts) it refuses in ``engine.check(case)``, with or
without ``allow_expensive``.  The rates behind the estimates are measured by bench/bench_cost.py,
which prints each estimate beside the measured time.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass

from .case import ParameterError

POINT_BUDGET = 250.0
"""CPU seconds one point may cost without allow_expensive: the full model's long-standing guard of
5e7 element-steps at ~5 us each (models/budget.py COST_LIMIT, bench/bench_models.py table 2)."""

COMMAND_BUDGET = 1800.0
"""CPU seconds the points of one command may cost together without allow_expensive: half an hour
of one core, above what the project's own commands need (a cold ``reproduce`` is ~5 CPU minutes,
docs/reproduce.md) and below a million points of any engine (~2 ms each at least)."""

POINT_OVERHEAD = 2e-3
"""CPU seconds a point costs besides its solve: the schema check, the summary, the cache entry
(bench/bench_cost.py: 1.2-2.3 ms a reduced-level point in a sweep)."""


MAX_POINTS = 1_000_000
"""The most points one command takes, even with allow_expensive: a sweep keeps every row (1-2 KB
with its summary, compare/cache.py) in memory and writes them to one table, ~2 GB at this count."""

WORKER_MEMORY = 150 * 2**20
"""Bytes a pool worker holds once its engines are loaded (~150 MB each, docs/reliability.md row 13)."""


def check_count(name: str, n: int, allow_expensive: bool = False) -> int:
    """A command's number of points: at most MAX_POINTS, and, unless ``allow_expensive``, not so many
    that their overhead alone (POINT_OVERHEAD each) passes COMMAND_BUDGET; checked before the points
    are made (--logspace 1 2 1e8 ran on for minutes building them)."""
    if n > MAX_POINTS:
        raise ParameterError(f"{name}: {n} points, more than the {MAX_POINTS} a command takes (every row is "
                             "kept in memory and in one table): split the work")
    if not check_allow(allow_expensive) and n * POINT_OVERHEAD > COMMAND_BUDGET:
        raise ParameterError(f"{name}: {n} points cost at least {_duration(n * POINT_OVERHEAD)} of CPU in their "
                             f"overhead alone, more than the {_duration(COMMAND_BUDGET)} a command may take without "
                             "allow_expensive=True (CLI: --allow-expensive)")
    return n


def max_workers() -> int:
    """The most pool processes this machine's memory holds (WORKER_MEMORY each), at least 1."""
    try:
        memory = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):   # not POSIX: no bound known but the cores'
        return 64 * (os.cpu_count() or 1)
    return max(1, memory // WORKER_MEMORY)


def check_workers(name: str, workers) -> int:
    """A number of local processes: a whole number from 1 to max_workers()."""
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ParameterError(f"{name} must be a whole number >= 1, got {workers!r}")
    if workers > max_workers():
        raise ParameterError(f"{name} must be at most {max_workers()} (this machine's memory at ~150 MB a "
                             f"process), got {workers}")
    return workers


@dataclass(frozen=True)
class Cost:
    """The expected cost of one deployment: ``seconds`` of CPU (solve and overhead) and ``what``
    made the estimate (the engine's own words: steps, elements, modes)."""

    seconds: float
    what: str

    @classmethod
    def of_steps(cls, steps: float, seconds_per_step: float, what: str) -> "Cost":
        return cls(POINT_OVERHEAD + steps * seconds_per_step, what)


def rayleigh_frequency(case) -> float:
    """The locked boom's first frequency in tau, to size a post-lock window: Rayleigh's cantilever
    with a tip mass, omega_1^2 = 3 EI / (L^3 (m_tip + 0.2357 m_boom)) (Blevins, Formulas for Natural
    Frequency and Mode Shape, table 8-1), in tau units Omega_1^2 = 3 H1 / (k (m_T + 0.2357)):
    within 3 % of the locked boom's for m_T = 0, exact as m_T grows."""
    return math.sqrt(3 * case.H1 / (case.k * (case.m_T + 0.2357)))


def _duration(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.3g} s"
    if seconds < 7200:
        return f"{seconds / 60:.3g} min"
    return f"{seconds / 3600:.3g} h"


def check_allow(allow_expensive) -> bool:
    """``allow_expensive`` as a bool, or a ParameterError (a string "no" would read as true)."""
    if not isinstance(allow_expensive, bool):
        raise ParameterError(f"allow_expensive must be True or False, got {allow_expensive!r}")
    return allow_expensive


def check(costs, n: int, *, allow_expensive: bool = False, command: str = "this command",
          weight: float = 1.0) -> float:
    """Refuse, unless ``allow_expensive``, a point beyond POINT_BUDGET or ``n`` points that together
    pass COMMAND_BUDGET.  ``costs``: (which point, its Cost) for the points, read lazily: a command
    over the budget is refused as soon as its first points pass it, its total extrapolated from
    them; ``weight``: how many points each stands for (a sample's).  Returns the total estimate in
    CPU seconds."""
    check_allow(allow_expensive)
    total, seen = 0.0, 0
    for label, c in costs:
        seen += 1
        total += weight * c.seconds
        if allow_expensive:
            continue
        if c.seconds > POINT_BUDGET:
            raise ParameterError(f"{label}: an estimated {_duration(c.seconds)} of CPU ({c.what}), more than the "
                                 f"{_duration(POINT_BUDGET)} a point may take without allow_expensive=True "
                                 "(CLI: --allow-expensive)")
        if total > COMMAND_BUDGET:
            whole = total / (weight * seen) * n
            raise ParameterError(f"{command}: {n} points estimated at ~{_duration(whole)} of CPU together "
                                 f"(from {seen} of them), more than the {_duration(COMMAND_BUDGET)} a command may "
                                 "take without allow_expensive=True (CLI: --allow-expensive); fewer points, or a "
                                 "cheaper engine")
    return total


SAMPLE = 1000
"""Points of a larger command whose estimates are added up first, evenly spread (``check_sample``),
so that a million-point command over its budget is refused in a second, not after a minute of
estimates."""


def check_sample(points: list, costs_of, *, allow_expensive: bool = False, command: str = "this command") -> None:
    """The budget of a command over SAMPLE evenly spread ``points``, each standing for its share
    (``costs_of(points)`` as ``check``'s costs); nothing when there are fewer points than that."""
    if allow_expensive or len(points) <= SAMPLE:
        return
    sample = [points[round(i * (len(points) - 1) / (SAMPLE - 1))] for i in range(SAMPLE)]
    check(costs_of(sample), len(points), command=command, weight=len(points) / SAMPLE)
