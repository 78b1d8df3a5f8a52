"""Engines: anything that maps a Case to a Deployment.

compare/ knows engines only through this interface:

    engine.name   a short label ("f4", "exudyn", "mycode")
    engine.key    a stable string of name, options and version: the cache key
    engine(case)  -> boomdeploy.Deployment
    engine.check(case)  optional: ParameterError before a sweep starts (what the engine cannot run)
    engine.cost(case)   optional: the expected boomdeploy.cost.Cost, for the cost guard

and, optionally, ``engine.version`` (written into tables and reports; compare/plugins.py
``engine_version``), ``engine.post_lock_periods`` and ``engine.refined()`` (the same engine on a
finer discretisation, for certification's convergence column).

The reduced levels, the Exudyn model and MuJoCo (compare/mujoco_engine.py) are built in; a
third-party code plugs in with ``Adapter`` or a ``module:callable`` word (compare/plugins.py,
docs/engines.md).  Engines are small frozen dataclasses, so they pickle into process pools and
Dask workers.  Every result passes the schema check (compare/schema.py) in ``safe_run``.
"""
from __future__ import annotations

import dataclasses
import functools
import json
from dataclasses import dataclass, field
from typing import Callable, Protocol

from ..case import Case, ParameterError, check_tau_max
from ..cost import Cost, check, check_sample
from ..provenance import stamp
from ..result import Deployment, check_window


class Engine(Protocol):
    name: str

    @property
    def key(self) -> str: ...

    def __call__(self, case: Case) -> Deployment: ...


def engine_key(name: str, options: dict, version: str | None) -> str:
    """An engine's cache key: its name, options and version as sorted JSON (every engine's ``key``)."""
    return json.dumps({"engine": name, "options": options, "version": version}, sort_keys=True)


def build_version(library: str, library_version: str | None) -> str:
    """A built-in engine's version: the package, its source hash and the library that computes."""
    v = stamp()
    return f"{v['boomdeploy']}+{v['source']}+{library}{library_version}"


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
        from ..reduced import default_tolerances

        return dataclasses.replace(default_tolerances(self.level), tau_max=self.tau_max)

    def check(self, case: Case) -> None:
        """A case whose deployment would take more steps than the solver's max_steps, or whose
        post-lock peak the modal search cannot sample."""
        from ..reduced.cost import check
        from ..reduced.levels import level

        tol = self._tolerances
        check(case, self.level, modes=self.modes, tau_max=tol.limit(case), max_steps=tol.max_steps)
        if self.post_lock_periods is not None:
            check_window(case, self.post_lock_periods)
            if level(self.level).equations == "derived":
                from ..reduced.postlock import check_window as check_modal_window

                check_modal_window(case, self.post_lock_periods)       # eq 14's modal peak search

    def cost(self, case: Case) -> Cost:
        from ..reduced.cost import estimate

        return estimate(case, self.level, modes=self.modes, tau_max=self._tolerances.limit(case),
                        post_lock_periods=self.post_lock_periods)[1]

    def __call__(self, case: Case) -> Deployment:
        from ..reduced import deploy

        return deploy(case, self.level, post_lock_periods=self.post_lock_periods, modes=self.modes,
                      tol=self._tolerances)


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

    def cost(self, case: Case) -> Cost:
        from ..models.accuracy import plan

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
        from dataclasses import replace

        if self.n_el is None or self.dtau is None:
            return replace(self, tol_tau_D=self.tol_tau_D / 2, tol_w_lock=self.tol_w_lock / 2)
        return replace(self, n_el=2 * self.n_el, dtau=self.dtau / 2)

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
    """A third-party engine: ``fn(case, **options) -> Deployment`` under a name and a version.

    ``fn`` must be a module-level function (so that it pickles for process pools).  ``options``
    are passed to it as keyword arguments and are part of the cache key, so the two never
    disagree; ``post_lock_periods`` (when not None) is passed too, and fn must then accept it.
    ``Adapter.from_function(fn, **options)`` takes name and version from the function's module
    (compare/plugins.py)."""

    name: str
    fn: Callable[..., Deployment]
    version: str
    options: dict = field(default_factory=dict)
    post_lock_periods: float | None = None

    def __post_init__(self):
        from .plugins import check_adapter

        check_adapter(self)

    @classmethod
    def from_function(cls, fn: Callable[..., Deployment], *, name: str | None = None,
                      version: str | None = None, post_lock_periods: float | None = None,
                      **options) -> "Adapter":
        from .plugins import adapter

        return adapter(fn, name=name, version=version, post_lock_periods=post_lock_periods, **options)

    @property
    def key(self) -> str:
        return engine_key(self.name, {**self.options, "post_lock_periods": self.post_lock_periods}, self.version)

    def __call__(self, case: Case) -> Deployment:
        extra = {} if self.post_lock_periods is None else {"post_lock_periods": self.post_lock_periods}
        return self.fn(case, **self.options, **extra)


def option_value(text: str):
    """A built-in engine option's value from its text: an int, a float, or true/false."""
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    if text in ("true", "false"):
        return text == "true"
    raise ParameterError(f"engine option value must be a number or true/false, got {text!r}")


def get_engine(spec: str, *, post_lock_periods: float | None = None) -> Engine:
    """An engine from a CLI word: a level name ("f4", "rigid", "ritz[:modes=8]", ...),
    "exudyn[:n_el=32:dtau=5e-4]" (options: the fields of ExudynEngine), "mujoco[:n=20:dt=1e-4]",
    an installed plug-in's name or "package.module:callable[:opt=val...]" (compare/plugins.py)."""
    from ..reduced.levels import BY_NAME
    from .plugins import is_import_word, parse_options, plugin

    if is_import_word(spec):
        return plugin(spec, post_lock_periods=post_lock_periods)
    name, *opts = spec.strip().split(":")
    options = parse_options(opts, spec, option_value)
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
    if name == "mujoco":
        from .mujoco_engine import MujocoEngine

        return MujocoEngine.from_options(post_lock_periods=post_lock_periods, **options)
    from .plugins import plugin

    return plugin(spec, post_lock_periods=post_lock_periods)


def safe_run(engine: Engine, case: Case) -> Deployment:
    """Run one engine on one case; an exception becomes a failed result with its reason, a result
    that breaks the schema (compare/schema.py) a failed one naming the engine and the field."""
    from ..result import Failure, Status

    from .schema import checked

    try:
        result = engine(case)
    except ParameterError:
        raise
    except (Exception, SystemExit) as exc:  # a broken engine is a recorded failure, not the end of a
        # sweep; sys.exit() inside one too (a new user's ended certify with no word and its code)
        return Deployment(case, engine.name, Status.FAILED, f"engine {engine.name!r} raised "
                          f"{type(exc).__name__}: {exc}", failure=Failure.EXCEPTION)
    return checked(engine.name, case, result)


def point_costs(points):
    """(label, Cost) of each point, after its engine's own ``check``; engines without ``cost`` left out."""
    for engine, case in points:
        own = getattr(engine, "check", None)
        if own is not None:
            own(case)
        estimate = getattr(engine, "cost", None)
        if estimate is not None:
            yield (f"{engine.name} at k = {case.k:g}, m_T = {case.m_T:g}, m_R = {case.m_R:g}, "
                   f"zeta = {case.zeta:g}", estimate(case))


def check_points(points, *, allow_expensive: bool = False, command: str = "this command") -> float:
    """Every (engine, case) point's own ``check`` and the cost guard over their estimates
    (boomdeploy.cost; a sample first when there are many).  Returns the estimated CPU seconds of
    the points together."""
    points = list(points)
    check_sample(points, point_costs, allow_expensive=allow_expensive, command=command)
    return check(point_costs(points), len(points), allow_expensive=allow_expensive, command=command)
