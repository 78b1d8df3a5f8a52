"""The cost guard: what a run may cost before anything is built (steps Exudyn can count,
element-steps, the size of Exudyn's dense linearisation), and the memo's run's estimated cost.
"""
from __future__ import annotations

import math

import numpy as np

from ..case import Case, ParameterError
from ..cost import POINT_BUDGET, rayleigh_frequency

WALL_LIMIT = 600.0      # s: default wall-clock guard of one deployment run
SECONDS_PER_ELEMENT_STEP = 5e-6   # CPU s an element-step costs (bench/bench_models.py, table 2: us/step/n_el)
COST_LIMIT = POINT_BUDGET / SECONDS_PER_ELEMENT_STEP
                        # 5e7 element-steps beyond which a run needs allow_expensive: 300x the default
                        # run's bound (n_el = 16, dtau = 1e-3, tau_max = 10)
MAX_STEPS = 2**31 - 1   # Exudyn counts steps in a 32-bit int: more wrap round to nonsense times
DENSE_LIMIT = 2.0**31   # bytes of Exudyn's dense M, K, D beyond which a run needs allow_expensive:
                        # ~9500 coordinates (2300 elements; the default run has 68)


def check_budget(steps: int, cost: float, coordinates: int, allow_expensive, *, step: str, run: str) -> None:
    """Refuse, before anything is built, a run of ``steps`` steps Exudyn cannot count (more than
    MAX_STEPS in one solve) or, unless ``allow_expensive`` (a bool), one of ``cost``
    element-steps beyond COST_LIMIT or of so many ODE2 ``coordinates`` that the dense matrices of
    Exudyn's linearisation (mass matrix, start accelerations, latch: M, K, D, 24 bytes each per
    coordinate squared) pass DENSE_LIMIT (n_el 20000 crashed Exudyn with a segmentation fault).
    step: the step size that makes the steps ("dtau = 1e-09"); run: what is run."""
    if not isinstance(allow_expensive, (bool, np.bool_)):
        raise ParameterError(f"allow_expensive must be True or False, got {allow_expensive!r}")
    if steps > MAX_STEPS:
        raise ParameterError(f"{step} makes {steps:.3g} steps, more than Exudyn's step counter holds "
                             f"({MAX_STEPS}): raise it")
    if allow_expensive:
        return
    dense = 24.0 * coordinates**2
    if cost > COST_LIMIT:
        raise ParameterError(f"{run}: an estimated {cost:.3g} element-steps, {cost / COST_LIMIT:.3g}x the "
                             f"{COST_LIMIT:.0e} allowed without allow_expensive=True (CLI: --allow-expensive); at "
                             f"~5 us each, {SECONDS_PER_ELEMENT_STEP * cost / 60:.0f} min")
    if dense > DENSE_LIMIT:
        raise ParameterError(f"{run}: {coordinates} coordinates make Exudyn's dense linearisation "
                             f"{dense / 2**30:.3g} GiB, more than the {DENSE_LIMIT / 2**30:.0f} GiB allowed without "
                             f"allow_expensive=True (CLI: --allow-expensive): fewer elements")


def estimated_cost(case: Case, *, n_el: int, dtau: float, tau_max: float,
                   post_lock_periods: float | None = None, full: bool = False) -> tuple[float, float]:
    """(element-steps, the longest stage's step count) of a run at most: deployment up to tau_max,
    then the post-lock window (boomdeploy.cost.rayleigh_frequency)."""
    steps = tau_max / dtau
    post = 0.0
    if post_lock_periods is not None:
        post = post_lock_periods * 2 * math.pi / rayleigh_frequency(case) / dtau
    return (2 if full else 1) * n_el * (steps + post), max(steps, post)

