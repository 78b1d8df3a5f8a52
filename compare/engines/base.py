"""What compare/ knows of an engine, and the helpers every engine shares.

The interface (``Engine``):

    engine.name   a short label ("f4", "exudyn", "mycode")
    engine.key    a stable string of name, options and version: the cache key
    engine(case)  -> boomdeploy.Deployment
    engine.check(case)  optional: ParameterError before a sweep starts (what the engine cannot run)
    engine.cost(case)   optional: the expected boomdeploy.cost.Cost, for the cost guard

and, optionally, ``engine.version`` (written into tables and reports, ``engine_version``),
``engine.post_lock_periods`` and ``engine.refined()`` (the same engine on a finer discretisation,
for certification's convergence column).  Engines are small frozen dataclasses, so they pickle
into process pools and Dask workers.  Every result passes the schema check (compare/schema.py)
in ``safe_run``; ``check_points`` holds a command's points to their checks and the cost guard.
"""
from __future__ import annotations

import dataclasses
import functools
import hashlib
import inspect
import json
import sys
from importlib import metadata
from typing import Protocol

from ...case import Case, ParameterError
from ...cost import check, check_sample
from ...provenance import stamp
from ...result import Deployment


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


def module_version(module) -> str:
    """A third-party module's version: its ``__version__`` or its distribution's, with a hash of
    its source appended (so editing the file reruns a cached sweep); "unversioned" without one."""
    if module is None:
        return "unversioned"
    version = getattr(module, "__version__", None)
    if version is None:
        top = module.__name__.split(".")[0]
        dists = metadata.packages_distributions().get(top, [])
        version = metadata.version(dists[0]) if dists else "unversioned"
    try:
        source = inspect.getsource(module).encode()
    except (OSError, TypeError):
        return str(version)
    return f"{version}+src{hashlib.sha256(source).hexdigest()[:10]}"


def engine_version(engine) -> str | None:
    """The version an engine states; for an engine object that states none, its module's
    (``module_version``, as an Adapter's), so that editing the engine's file reruns a cached
    sweep; None where neither is known."""
    v = getattr(engine, "version", None)
    if v is not None:
        return str(v)
    module = sys.modules.get(type(engine).__module__)
    return None if module is None else _module_version_cached(module.__name__)


@functools.lru_cache(maxsize=None)
def _module_version_cached(name: str) -> str:
    return module_version(sys.modules[name])


def describe(engine) -> dict:
    """Name, version and cache key of an engine: what tables and reports record."""
    return {"name": engine.name, "version": engine_version(engine), "key": engine.key}


def safe_run(engine: Engine, case: Case) -> Deployment:
    """Run one engine on one case; an exception becomes a failed result with its reason, a result
    that breaks the schema (compare/schema.py) a failed one naming the engine and the field."""
    from ...result import Failure, Status
    from ..schema import checked

    try:
        result = engine(case)
    except ParameterError:
        raise
    except (Exception, SystemExit) as exc:  # a broken engine is a recorded failure, not the end of a
        # sweep; sys.exit() inside one too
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


def allowing_expensive(engine):
    """``engine``, told to run beyond the cost guard where it keeps a guard of its own inside its
    run (an ``allow_expensive`` dataclass field: the full model's, whichever word made it); any
    other engine as it is (check_points is its guard)."""
    if dataclasses.is_dataclass(engine) and "allow_expensive" in {f.name for f in dataclasses.fields(engine)}:
        return dataclasses.replace(engine, allow_expensive=True)
    return engine


def check_points(points, *, allow_expensive: bool = False, command: str = "this command") -> float:
    """Every (engine, case) point's own ``check`` and the cost guard over their estimates
    (boomdeploy.cost; a sample first when there are many).  Returns the estimated CPU seconds of
    the points together."""
    points = list(points)
    check_sample(points, point_costs, allow_expensive=allow_expensive, command=command)
    return check(point_costs(points), len(points), allow_expensive=allow_expensive, command=command)
