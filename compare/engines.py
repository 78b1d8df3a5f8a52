"""Engines: anything that maps a Case to a Deployment.

compare/ knows engines only through this interface:

    engine.name   a short label ("f4", "exudyn", "mycode")
    engine.key    a stable string of name, options and version: the cache key
    engine(case)  -> boomdeploy.Deployment
    engine.check(case)  optional: ParameterError before a sweep starts (e.g. a cost guard)

The reduced levels and the Exudyn model are the first engines; a third-party code plugs in with
``Adapter`` (see docs/engines.md).  Engines are small frozen dataclasses, so they pickle into
process pools and Dask workers.
"""
from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from typing import Callable, Protocol

from ..case import Case, ParameterError
from ..provenance import stamp
from ..result import Deployment


class Engine(Protocol):
    name: str

    @property
    def key(self) -> str: ...

    def __call__(self, case: Case) -> Deployment: ...


def _key(name: str, options: dict, version: str | None) -> str:
    return json.dumps({"engine": name, "options": options, "version": version}, sort_keys=True)


@dataclass(frozen=True)
class ReducedEngine:
    """One reduced level (boomdeploy.reduced; reduced/levels.py lists them); ``modes``: N of the
    ritz level (None: its default)."""

    level: str = "f4"
    post_lock_periods: float | None = None
    tau_max: float | None = None
    modes: int | None = None

    def __post_init__(self):
        from ..reduced import check_level
        from ..reduced.levels import check_modes

        check_level(self.level)
        check_modes(self.level, self.modes)

    @property
    def name(self) -> str:
        return self.level if self.modes is None else f"{self.level}:modes={self.modes}"

    @property
    def key(self) -> str:
        v = stamp()
        options = {"post_lock_periods": self.post_lock_periods, "tau_max": self.tau_max}
        if self.modes is not None:
            options["modes"] = self.modes
        return _key(self.name, options, f"{v['boomdeploy']}+{v['source']}+numba{v['numba']}")

    def __call__(self, case: Case) -> Deployment:
        from ..reduced import default_tolerances, deploy

        return deploy(case, self.level, post_lock_periods=self.post_lock_periods, modes=self.modes,
                      tol=dataclasses.replace(default_tolerances(self.level), tau_max=self.tau_max))


@dataclass(frozen=True)
class ExudynEngine:
    """The full flexible multibody model (boomdeploy.models): error bars from a second
    discretisation; n_el and dtau None: refined to the accuracy target ``tol_tau_D``,
    ``tol_w_lock``; estimate False: one run, no error bars."""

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
        from ..models.accuracy import plan

        plan(case, **self._options())

    @property
    def key(self) -> str:
        v = stamp()
        options = {f: getattr(self, f) for f in self.__dataclass_fields__ if f != "allow_expensive"}
        return _key(self.name, options, f"{v['boomdeploy']}+{v['source']}+exudyn{v['exudyn']}")

    def __call__(self, case: Case) -> Deployment:
        from ..models import deploy

        return deploy(case, **self._options())

    def _options(self) -> dict:
        from ..models import Accuracy

        return dict(n_el=self.n_el, dtau=self.dtau, post_lock_periods=self.post_lock_periods, full=self.full,
                    estimate=self.estimate, tau_max=self.tau_max,
                    tol=Accuracy(tau_D=self.tol_tau_D, w_lock=self.tol_w_lock), allow_expensive=self.allow_expensive)


@dataclass(frozen=True)
class Adapter:
    """A third-party engine: ``fn(case) -> Deployment`` under a name and a version.

    ``fn`` must be a module-level function (so that it pickles for process pools); ``options``
    are what the caller wants in the cache key besides name and version."""

    name: str
    fn: Callable[[Case], Deployment]
    version: str
    options: dict = field(default_factory=dict)

    @property
    def key(self) -> str:
        return _key(self.name, self.options, self.version)

    def __call__(self, case: Case) -> Deployment:
        return self.fn(case)


def _option(text: str):
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    if text in ("true", "false"):
        return text == "true"
    raise ParameterError(f"engine option value must be a number or true/false, got {text!r}")


def get_engine(spec: str, *, post_lock_periods: float | None = None) -> Engine:
    """An engine from a CLI word: a level name ("f4", "rigid", "ritz[:modes=8]", ...) or
    "exudyn[:n_el=32:dtau=5e-4]" (options: the fields of ExudynEngine)."""
    from ..reduced.levels import BY_NAME, NAMES

    name, *opts = spec.strip().split(":")
    options = {}
    for item in filter(None, opts):
        k, sep, v = item.partition("=")
        if not sep:
            raise ParameterError(f"engine option must be name=value, got {item!r} in {spec!r}")
        options[k.strip()] = _option(v.strip())
    if name in BY_NAME:
        known = BY_NAME[name].options
        unknown = set(options) - set(known)
        if unknown:
            raise ParameterError(f"the reduced level {name!r} takes "
                                 f"{'the option(s) ' + ', '.join(known) if known else 'no options'}, "
                                 f"got {sorted(unknown)}")
        return ReducedEngine(name, post_lock_periods, **options)
    if name == "exudyn":
        known = set(ExudynEngine.__dataclass_fields__) - {"post_lock_periods", "allow_expensive"}   # CLI flags
        unknown = set(options) - known
        if unknown:
            raise ParameterError(f"unknown exudyn option(s) {sorted(unknown)}; known: {', '.join(sorted(known))}")
        return ExudynEngine(post_lock_periods=post_lock_periods, **options)
    raise ParameterError(f"unknown model {name!r}; known: {', '.join(NAMES)}, exudyn")


def safe_run(engine: Engine, case: Case) -> Deployment:
    """Run one engine on one case; an exception becomes a failed result with its reason."""
    from ..result import Failure, Status

    try:
        return engine(case)
    except ParameterError:
        raise
    except Exception as exc:  # a broken engine is a recorded failure, not the end of a sweep
        return Deployment(case, engine.name, Status.FAILED, f"{type(exc).__name__}: {exc}",
                          failure=Failure.EXCEPTION)
