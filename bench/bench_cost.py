"""The cost guard's estimates (boomdeploy/cost.py) beside what the runs take, side by side.

    python bench/bench_cost.py

Prints, per engine and case: the estimated steps and CPU seconds, the solver's own step count and
the measured seconds, and their ratios (the rates in reduced/cost.py, compare/engines/mujoco.py and
models/budget.py come from these figures).  The estimates assume lock-up by two rigid lock-up times,
so a ratio above 1 is expected where a case locks at about the rigid time.
"""
from __future__ import annotations

import time

from boomdeploy import Case
from boomdeploy.compare.engines import ReducedEngine, safe_run
from boomdeploy.compare.engines import MujocoEngine
from boomdeploy.reduced.cost import estimate

ROWS = [(ReducedEngine("f4"), Case(k)) for k in (1e-6, 1e-3, 1.0, 100.0)] + \
       [(ReducedEngine("ritz", modes=N), Case(k)) for N, k in ((8, 1.0), (16, 1.0), (16, 0.01))] + \
       [(MujocoEngine(n=n), Case(k)) for n, k in ((20, 0.5), (40, 2.0))]


def main() -> None:
    print(f"{'engine':<16}{'k':>8}{'est. steps':>12}{'steps':>10}{'est. s':>10}{'s':>10}{'s ratio':>9}")
    for engine, case in ROWS:
        safe_run(engine, case)                       # compiled code and caches warm
        start = time.process_time()
        result = safe_run(engine, case)
        seconds = time.process_time() - start
        cost = engine.cost(case)
        if isinstance(engine, ReducedEngine):
            steps, _ = estimate(case, engine.level, modes=engine.modes, tau_max=100.0)
            taken = result.info.get("n_steps")
        else:
            steps = taken = None
        print(f"{engine.name:<16}{case.k:>8g}{steps or float('nan'):>12.3g}{taken or float('nan'):>10.3g}"
              f"{cost.seconds:>10.3g}{seconds:>10.3g}{cost.seconds / seconds:>9.2f}")


if __name__ == "__main__":
    main()
