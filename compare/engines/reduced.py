"""The reduced levels as an engine (boomdeploy.reduced; reduced/levels.py describes each level)."""
from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass

from ...case import Case, check_tau_max
from ...cost import Cost
from ...provenance import stamp
from ...result import Deployment, check_window
from .base import build_version, engine_key


@dataclass(frozen=True)
class ReducedEngine:
    """One reduced level; ``modes``: N of the ritz level (None: its default)."""

    level: str = "f4"
    post_lock_periods: float | None = None
    tau_max: float | None = None
    modes: int | None = None

    def __post_init__(self):
        from ...reduced import check_level
        from ...reduced.levels import check_modes

        check_level(self.level)
        check_modes(self.level, self.modes)
        if self.tau_max is not None:
            check_tau_max("tau_max", self.tau_max)

    @property
    def name(self) -> str:
        return self.level if self.modes is None else f"{self.level}:modes={self.modes}"

    @property
    def version(self) -> str:
        return build_version("numba", stamp()["numba"])

    @property
    def key(self) -> str:
        options = {"post_lock_periods": self.post_lock_periods, "tau_max": self.tau_max}
        if self.modes is not None:
            options["modes"] = self.modes
        return engine_key(self.name, options, self.version)

    @functools.cached_property
    def _tolerances(self):
        from ...reduced import default_tolerances

        return dataclasses.replace(default_tolerances(self.level), tau_max=self.tau_max)

    def check(self, case: Case) -> None:
        """A case whose deployment would take more steps than the solver's max_steps, or whose
        post-lock peak the modal search cannot sample."""
        from ...reduced.cost import check
        from ...reduced.levels import level

        tol = self._tolerances
        check(case, self.level, modes=self.modes, tau_max=tol.limit(case), max_steps=tol.max_steps)
        if self.post_lock_periods is not None:
            check_window(case, self.post_lock_periods)
            if level(self.level).equations == "derived":
                from ...reduced.postlock import check_window as check_modal_window

                check_modal_window(case, self.post_lock_periods)       # eq 14's modal peak search

    def cost(self, case: Case) -> Cost:
        from ...reduced.cost import estimate

        return estimate(case, self.level, modes=self.modes, tau_max=self._tolerances.limit(case),
                        post_lock_periods=self.post_lock_periods)[1]

    def __call__(self, case: Case) -> Deployment:
        from ...reduced import deploy

        return deploy(case, self.level, post_lock_periods=self.post_lock_periods, modes=self.modes,
                      tol=self._tolerances)
