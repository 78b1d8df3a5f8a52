"""Typed sweep records: one frozen ``SweepRecord`` per (engine, case) point of a sweep.

A sweep hands its callers records, never dicts: the engine that ran (``EngineId``: name, cache
key, version, options), the case, the scalar answers with their error bars, the status, the
failure and the warnings.  The flat row dict (``SweepRecord.row``, ``SweepRecord.from_row``) exists
only at the two boundaries, the cache's JSON entries (compare/cache.py) and the CSV tables (the
CLI's ``sweep``): the engine's summary flattened, case first, the error bars and the warnings'
kinds last, in a fixed order that the entries' bytes and the tables' columns follow.
"""
from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from ..case import Case
from ..result import QUANTITIES, Caveat, Concern, Deployment, Errors, Failure, Status
from .engines import engine_version

_PLAIN = (bool, int, float, str, type(None))


def options_of(engine) -> dict:
    """An engine's settings: an Adapter's ``options`` (with its post_lock_periods), else the plain
    fields (numbers, words, None) of a dataclass engine; {} for any other engine object."""
    given = getattr(engine, "options", None)
    if isinstance(given, Mapping):
        return {**given, "post_lock_periods": getattr(engine, "post_lock_periods", None)}
    if dataclasses.is_dataclass(engine):
        return {f.name: v for f in dataclasses.fields(engine) if isinstance(v := getattr(engine, f.name), _PLAIN)}
    return {}


@dataclass(frozen=True)
class EngineId:
    """Which engine made a record: its name, cache key, version and options (``options_of``)."""

    name: str
    key: str
    version: str | None
    options: Mapping = field(default_factory=dict, compare=False)

    @classmethod
    def of(cls, engine) -> "EngineId":
        return cls(engine.name, engine.key, engine_version(engine), options_of(engine))


def _float(x) -> float:
    """A row's number: JSON's null is an absent value, nan."""
    return math.nan if x is None else float(x)


def _json(x: float):
    """A record's number in a row: JSON has no nan, so an absent (non-finite) value is null."""
    return None if not math.isfinite(x) else float(x)


@dataclass(frozen=True)
class SweepRecord:
    """One point of a sweep: the case, the engine, the answers (nan where absent: a failed run, no
    post-lock phase), their error bars (``errors``, None where not estimated), status, reason,
    failure, warnings; ``post_lock`` (the post-lock window and its engine's details), ``info`` (the
    engine's own details) and ``provenance`` as the engine's summary gave them."""

    case: Case
    engine: EngineId
    status: Status
    reason: str
    failure: Failure | None = None
    tau_D: float = math.nan
    w_lock: float = math.nan
    theta_dot_lock: float = math.nan
    v_lock: float = math.nan
    M_R_peak: float = math.nan
    errors: Errors | None = None
    warnings: tuple[Caveat, ...] = ()
    post_lock: Mapping = field(default_factory=dict, compare=False)
    info: Mapping = field(default_factory=dict, compare=False)
    provenance: Mapping = field(default_factory=dict, compare=False)

    @property
    def locked(self) -> bool:
        return self.status is Status.LOCKED

    def value(self, q: str) -> float:
        """Quantity ``q`` (one of result.QUANTITIES) when the point locked, else nan."""
        return getattr(self, q) if self.locked else math.nan

    def error(self, q: str) -> float:
        """The error bar of ``q``, nan where not estimated."""
        return math.nan if self.errors is None else getattr(self.errors, q)

    @property
    def concerns(self) -> frozenset[Concern]:
        """The kinds of the record's warnings."""
        return frozenset(w.kind for w in self.warnings)

    def row(self) -> dict:
        """The flat row of the cache entries and the CSV tables (keys and order as ``sweep.row``)."""
        errors = self.errors.as_dict() if self.errors is not None else None
        return {**self.case.as_dict(), "model": self.engine.name, "engine_version": self.engine.version,
                "engine_key": self.engine.key, "status": self.status.value, "reason": self.reason,
                **{q: _json(getattr(self, q)) for q in QUANTITIES},
                "failure": None if self.failure is None else self.failure.value, **self.post_lock,
                "errors": errors, "warnings": [w.as_dict() for w in self.warnings], "info": dict(self.info),
                "provenance": dict(self.provenance),
                **{f"{q}_err": (errors or {}).get(q) for q in QUANTITIES},
                "warning_kinds": ";".join(sorted({w.kind.value for w in self.warnings}))}

    @classmethod
    def of(cls, result: Deployment, engine: EngineId) -> "SweepRecord":
        """The record of an engine's result (read through its summary, as its row is)."""
        s = result.summary()
        return cls.from_row({**s, **s["case"]}, engine)

    @classmethod
    def from_row(cls, row: Mapping, engine: EngineId) -> "SweepRecord":
        """The record of a flat row made by ``engine``; ValueError (KeyError, TypeError inside it)
        where the row does not make one."""
        try:
            errors = row["errors"]
            return cls(
                case=Case.from_dict(row), engine=engine, status=Status(row["status"]), reason=row["reason"],
                failure=None if row["failure"] is None else Failure(row["failure"]),
                **{q: _float(row[q]) for q in QUANTITIES},
                errors=None if errors is None else Errors(**{q: _float(errors[q]) for q in QUANTITIES},
                                                          method=errors["method"]),
                warnings=tuple(Caveat(Concern(w["kind"]), w["message"], _float(w["tau"]), _float(w["margin"]))
                               for w in row["warnings"]),
                post_lock={k: v for k, v in row.items() if k.startswith("post_lock_")},
                info=row["info"], provenance=row["provenance"])
        except (KeyError, TypeError, AttributeError) as err:
            raise ValueError(f"the row makes no sweep record ({type(err).__name__}: {err})") from None
