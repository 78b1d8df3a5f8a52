"""The run of a built Model, by responsibility: the solver settings and solve (models/solver.py),
the cost guard (models/budget.py), lock-up location and the latch (models/lockup.py), the start
state (models/start.py), the staged run (models/stages.py) and the memo's own case
(models/memo.py).  This module keeps their former names importable from here.
"""
from __future__ import annotations

from ..result import LockUp
from .budget import (COST_LIMIT, DENSE_LIMIT, MAX_STEPS, SECONDS_PER_ELEMENT_STEP, WALL_LIMIT, check_budget,
                     estimated_cost)
from .lockup import SIMULTANEOUS, RootAngles, latch, locate
from .memo import check_run, locked_frequency, simulate
from .solver import (VERLET_SAFETY, Sigint, StepWatch, check_verlet_step, force_scale, linearized, mass_matrix,
                     residual_floor, settings, time_word, user_step, verlet_dt_limit)
from .stages import EndReason, Run, Stage, StagedRunFailure, StepState, run_stages
from .start import start_state

__all__ = ["COST_LIMIT", "DENSE_LIMIT", "MAX_STEPS", "SECONDS_PER_ELEMENT_STEP", "WALL_LIMIT", "check_budget",
           "estimated_cost", "SIMULTANEOUS", "RootAngles", "latch", "locate", "check_run", "locked_frequency",
           "simulate", "VERLET_SAFETY", "Sigint", "StepWatch", "check_verlet_step", "force_scale", "linearized",
           "mass_matrix", "residual_floor", "settings", "time_word", "user_step", "verlet_dt_limit", "EndReason",
           "Run", "Stage", "StagedRunFailure", "StepState", "run_stages", "start_state", "LockUp"]
