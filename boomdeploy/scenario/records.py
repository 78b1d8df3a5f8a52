"""A scenario's records: when to stop (End), how to integrate (Solver), and the Scenario itself,
which validates its hub, booms, end, scales and solver together on construction."""
from __future__ import annotations

from dataclasses import dataclass, field

from ..checks import ParameterError, nonnegative, positive, real
from ..units import Scales, sized
from .boom import Boom
from .laws import LAW_TIME_LIMIT, LAW_TIME_LIMIT_MAX, law_time_limit
from .parts import HUBS, LATCHES, Hub

EVENTS = (None, "first-locked", "all-locked")


@dataclass(frozen=True)
class End:
    """When the run stops: at ``time``, or ``after`` this long after ``event`` ("first-locked" or
    "all-locked") if that comes first (then ``time`` only bounds the wait for the event)."""

    time: float
    event: str | None = None
    after: float = 0.0

    def check(self, where="end"):
        object.__setattr__(self, "time", sized(positive, f"{where}.time", self.time))
        if self.event not in EVENTS:
            raise ParameterError(f"{where}.event must be one of {EVENTS[1:]} or absent, got {self.event!r}")
        object.__setattr__(self, "after", sized(nonnegative, f"{where}.after", self.after))

    @property
    def horizon(self) -> float:
        """The latest time a run can reach: ``time``, + ``after`` with an event (which may come at
        ``time``)."""
        return self.time + (self.after if self.event else 0.0)


METHODS = ("generalized-alpha", "verlet")


@dataclass(frozen=True)
class Solver:
    """The time integration: fixed step ``dt`` (None: end.time / 2000) and the ``method``:

    - ``generalized-alpha`` (the default, every scenario): Exudyn's implicit index-3 solver with
      ``spectral_radius`` rho_inf (0.8: the tuned default of the memo's runs, docs/models.md).  It
      keeps linear momentum to round-off but angular momentum and energy only to its order
      (second; measured in tests/test_scenario.py);
    - ``verlet``: Exudyn's explicit velocity Verlet, a symplectic partitioned Runge-Kutta method,
      which keeps every quadratic invariant of the form p' D q exactly (Hairer, Lubich & Wanner,
      Geometric Numerical Integration, 2nd ed. 2006, sec. IV.2), so linear and angular momentum to
      round-off, and the energy without drift (sec. IX.8).  This holds because every mass matrix
      here is constant (cables, point masses, the planar hub) and every force is internal and
      frame-indifferent.  It solves no constraints: each root pin becomes an isotropic spring as
      stiff as one element of its boom (EA n_el / L), latches must be springs (or none), the hub
      fixed or free, and dt below its stability limit (checked at the start, ``run.verlet_dt_limit``).
      Dampers make it first order and no longer conservative.

    ``law_time_limit``: the longest one evaluation of a law or a prescribed hub's function may take,
    in seconds (LAW_TIME_LIMIT; docs/schema.md, "Laws", says which kind of law it holds for)."""

    dt: float | None = None
    spectral_radius: float = 0.8
    method: str = "generalized-alpha"
    law_time_limit: float = LAW_TIME_LIMIT

    def check(self, where="solver"):
        if self.dt is not None:
            object.__setattr__(self, "dt", sized(positive, f"{where}.dt", self.dt))
        rho = real(f"{where}.spectral_radius", self.spectral_radius)
        if not 0 <= rho <= 1:
            raise ParameterError(f"{where}.spectral_radius must be in [0, 1], got {rho}")
        object.__setattr__(self, "spectral_radius", rho)
        if self.method not in METHODS:
            raise ParameterError(f"{where}.method must be one of {', '.join(METHODS)}, got {self.method!r}")
        limit = positive(f"{where}.law_time_limit", self.law_time_limit)
        if limit > LAW_TIME_LIMIT_MAX:
            raise ParameterError(f"{where}.law_time_limit must be <= {LAW_TIME_LIMIT_MAX:g} s, got {limit:g}")
        object.__setattr__(self, "law_time_limit", limit)

    @property
    def explicit(self) -> bool:
        return self.method == "verlet"


@dataclass(frozen=True)
class Scenario:
    """A hub, its booms (a tuple, one or more), when to stop and how to integrate; validated on
    construction."""

    hub: Hub
    booms: tuple
    end: End
    scales: Scales = field(default_factory=Scales)
    solver: Solver = field(default_factory=Solver)
    name: str = ""

    @property
    def dt(self) -> float:
        return self.solver.dt if self.solver.dt is not None else self.end.time / 2000

    def __post_init__(self):
        if not isinstance(self.name, str):
            raise ParameterError(f"name must be a string, got {self.name!r}")
        if not isinstance(self.solver, Solver):
            raise ParameterError(f"solver must be a Solver, got {self.solver!r}")
        self.solver.check()
        if type(self.hub) not in HUBS.values():
            raise ParameterError(f"hub must be one of {', '.join(c.__name__ for c in HUBS.values())}, got {self.hub!r}")
        with law_time_limit(self.solver.law_time_limit):   # a prescribed hub's functions are evaluated at t = 0
            self.hub.check()
        booms = tuple(self.booms) if isinstance(self.booms, (list, tuple)) else None
        if not booms:
            raise ParameterError(f"booms must be a non-empty list of Boom, got {self.booms!r}")
        for i, b in enumerate(booms):
            if not isinstance(b, Boom):
                raise ParameterError(f"boom[{i}] must be a Boom, got {b!r}")
            b.check(f"boom[{i}]")
        object.__setattr__(self, "booms", booms)
        if not isinstance(self.end, End):
            raise ParameterError(f"end must be an End, got {self.end!r}")
        self.end.check()
        if not isinstance(self.scales, Scales):
            raise ParameterError(f"scales must be a Scales, got {self.scales!r}")
        self.scales.check()
        if self.solver.explicit:
            if self.hub.constrained:
                hubs = " or ".join(c.kind for c in HUBS.values() if not c.constrained)
                raise ParameterError(f"solver.method = 'verlet' solves no constraints: the hub must be {hubs}, "
                                     f"got {type(self.hub).__name__}")
            for i, b in enumerate(booms):
                if b.latch.constrained:
                    latches = " or ".join(c.__name__ for c in LATCHES.values() if not c.constrained)
                    raise ParameterError(f"boom[{i}].latch: solver.method = 'verlet' solves no constraints, so "
                                         f"a {b.latch.kind} latch cannot engage: use a {latches}")
        if self.dt >= self.end.time:
            raise ParameterError(f"solver.dt must be < end.time = {self.end.time:g}, got {self.dt:g}")
        if self.end.event is not None and all(b.clamped or b.free for b in booms):
            raise ParameterError(f"end.event = {self.end.event!r} waits for a lock-up, and no boom can lock (each is "
                                 "clamped, lock angle 0, or free, lock angle pi): leave the event out")
