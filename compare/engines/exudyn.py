"""The full flexible multibody model (boomdeploy.models, on Exudyn) as an engine."""
from __future__ import annotations

from dataclasses import dataclass, replace

from ...case import Case
from ...cost import Cost
from ...provenance import stamp
from ...result import Deployment
from .base import build_version, engine_key


@dataclass(frozen=True)
class ExudynEngine:
    """The full model: error bars from a second discretisation; n_el and dtau None: refined to the
    accuracy target ``tol_tau_D``, ``tol_w_lock``; estimate False: one run, no error bars."""

    n_el: int | None = None
    dtau: float | None = None
    post_lock_periods: float | None = None
    full: bool = False
    estimate: bool = True
    tau_max: float | None = None
    tol_tau_D: float = 1e-3
    tol_w_lock: float = 2e-3
    allow_expensive: bool = False     # run beyond the cost guard (not in the key: same results)

    @property
    def name(self) -> str:
        return "exudyn"

    def check(self, case: Case) -> None:
        """What deploy refuses (the cost guard among it), before a sweep starts."""
        from ...models.accuracy import plan

        plan(case, **self._options())

    def cost(self, case: Case) -> Cost:
        from ...models.accuracy import plan

        return plan(case, **{**self._options(), "allow_expensive": True}).cost   # the guard is check_points'

    @property
    def version(self) -> str:
        return build_version("exudyn", stamp()["exudyn"])

    @property
    def key(self) -> str:
        options = {f: getattr(self, f) for f in self.__dataclass_fields__ if f != "allow_expensive"}
        return engine_key(self.name, options, self.version)

    def refined(self) -> "ExudynEngine":
        """The convergence check of certification: twice the elements and half the step, or,
        where those are chosen by the accuracy target, half the targets."""
        if self.n_el is None or self.dtau is None:
            return replace(self, tol_tau_D=self.tol_tau_D / 2, tol_w_lock=self.tol_w_lock / 2)
        return replace(self, n_el=2 * self.n_el, dtau=self.dtau / 2)

    def __call__(self, case: Case) -> Deployment:
        from ...models import deploy

        return deploy(case, **self._options())

    def _options(self) -> dict:
        from ...models import Accuracy

        return dict(n_el=self.n_el, dtau=self.dtau, post_lock_periods=self.post_lock_periods, full=self.full,
                    estimate=self.estimate, tau_max=self.tau_max,
                    tol=Accuracy(tau_D=self.tol_tau_D, w_lock=self.tol_w_lock), allow_expensive=self.allow_expensive)
