"""The run of a built Model, by responsibility: the solver settings and solve (models/solver.py),
the cost guard (models/budget.py), lock-up location and the latch (models/lockup.py), the start
state (models/start.py), the staged run (models/stages.py) and the memo's own case
(models/memo.py).  This module keeps their former names importable from here.
"""
from __future__ import annotations

from .budget import (COST_LIMIT, DENSE_LIMIT, MAX_STEPS, SECONDS_PER_ELEMENT_STEP, WALL_LIMIT,  # noqa: F401
                     check_budget, estimated_cost)
from .lockup import SIMULTANEOUS, RootAngles, latch, locate  # noqa: F401
from .memo import check_run, locked_frequency, simulate  # noqa: F401
from .solver import (VERLET_SAFETY, Sigint, StepWatch, check_verlet_step, force_scale, linearized,  # noqa: F401
                     mass_matrix, residual_floor, settings, time_word, user_step, verlet_dt_limit)
from .stages import EndReason, Run, Stage, StagedRunFailure, run_stages  # noqa: F401
from .start import start_state  # noqa: F401
from ..result import LockUp  # noqa: F401  (tests/test_scenario_drives.py reads run.LockUp)
