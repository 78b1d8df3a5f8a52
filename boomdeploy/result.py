"""Result types shared by every engine (reduced levels, Exudyn, third-party adapters), and those of
a scenario's run (ScenarioResult, LockUp, Shape: computed by models/outputs.py).

Words as in the memo: tau_D is the first tau with theta = pi/2, w_lock is w/L at tau_D (tip
deflection in the root-tangent frame), M_R is the root bending moment over EI/L.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from enum import Enum
from typing import TYPE_CHECKING

import numpy as np

from .case import Case, ParameterError, positive

if TYPE_CHECKING:
    from .scenario import Scenario


class Status(str, Enum):
    LOCKED = "locked"          # reached theta = pi/2
    NO_LOCKUP = "no-lockup"    # never reached it within the time allowed
    FAILED = "failed"          # the solver broke down or the motion blew up


class Failure(Enum):
    """Why a run FAILED, one member per cause (as diffrax's RESULTS): each carries the sentence a
    person reads and whether it is ``transient`` (it may not recur on the same input, such as a
    wall-clock limit: sweeps do not cache it).  The result's ``reason`` adds the particulars."""

    def __new__(cls, code: str, message: str, transient: bool = False):
        member = object.__new__(cls)
        member._value_ = code
        member.message = message
        member.transient = transient
        return member

    BLOW_UP = "blow-up", "the motion grew without bound"
    SINGULAR = "singular", "the mass matrix became singular"
    SOLVER = "solver", "the solver broke down"
    UNDETERMINED_LOCK = "undetermined-lock", "theta creeps to pi/2: the lock-up instant is set by round-off"
    LOCKUP_LOST = "lockup-lost", "the lock-up crossing could not be located"
    WALL_CLOCK = "wall-clock", "the wall-clock limit was reached", True
    EXCEPTION = "exception", "the engine raised an exception", True
    INVALID_RESULT = "invalid-result", "the engine's result breaks the result schema"


class Concern(Enum):
    """Kinds of warning a result may carry beside its status."""

    FRAGILE_PASSAGE = "fragile-first-passage"    # theta came close to pi/2 before it crossed
    CONSERVATION = "conservation"                # a law the level should keep was broken
    ERROR_BAR = "error-bar"                      # the error estimate is above the accuracy target
    RESOLUTION = "resolution"                    # an input at the edge of what the engine resolves


@dataclass(frozen=True)
class Caveat:
    """One warning: its kind, a sentence, and where it applies (tau, margin: nan where none)."""

    kind: Concern
    message: str
    tau: float = math.nan
    margin: float = math.nan

    def as_dict(self) -> dict:
        return {"kind": self.kind.value, "message": self.message, "tau": _num(self.tau),
                "margin": _num(self.margin)}


QUANTITIES = ("tau_D", "w_lock", "theta_dot_lock", "v_lock", "M_R_peak")
"""The scalar answers of a deployment that carry error estimates."""


@dataclass(frozen=True)
class Errors:
    """Estimated absolute errors of a result's scalars (nan: not estimated), and how they were made."""

    tau_D: float = math.nan
    w_lock: float = math.nan
    theta_dot_lock: float = math.nan
    v_lock: float = math.nan
    M_R_peak: float = math.nan
    method: str = ""

    def as_dict(self) -> dict:
        return {**{q: _num(getattr(self, q)) for q in QUANTITIES}, "method": self.method}


SAFETY = 3.0
"""F_s of the grid convergence index for two grids (P. J. Roache, Verification and Validation in
Computational Science and Engineering, Hermosa, 1998, ch. 5): an error bar is SAFETY |D_q| with
the refinement ratio 2 and the order 1 (models/accuracy.py; compare/reference.py's ladders)."""


class RunFailure(Exception):
    """Raised inside an engine where a run breaks down; the engine's entry point turns it into a
    FAILED result once, at the top.  ``histories``: what was computed before it broke."""

    def __init__(self, failure: Failure, reason: str, histories: "Histories | None" = None):
        super().__init__(reason)
        self.failure, self.reason, self.histories = failure, reason, histories


def check_lock_rate(theta_dot: float, resolution: float, angle: str = "pi/2") -> None:
    """Raise RunFailure when a crossing of the lock angle (``angle``, as the message names it) at
    rate theta_dot is no lock-up instant.

    With heavy damping (zeta -> 1) theta creeps to pi/2 and overshoots it by ~exp(-zeta tau); once
    the rate at the crossing is below what the engine resolves (``resolution``, e.g. 1e3 times an
    integrator's absolute tolerance), the crossing time is set by round-off, not by the physics.
    A negative rate at a located crossing means the motion changed sign within one step: the
    step does not resolve it (a run that diverges, or a step too large; seen with a stiff state
    feedback in a drive law)."""
    if theta_dot < 0:
        raise RunFailure(Failure.LOCKUP_LOST, f"theta crossed {angle} moving backwards (theta' = {theta_dot:.3g}): "
                         "the motion changes within one step, so the step does not resolve it (a diverging run "
                         "or a step too large)")
    if theta_dot < resolution:
        raise RunFailure(Failure.UNDETERMINED_LOCK, f"theta reached {angle} at theta' = {theta_dot:.3g} < {resolution:g}, "
                         f"the engine's resolution: it creeps to {angle} and the crossing time is set by round-off "
                         "(lock-up instant undetermined)")


@dataclass(frozen=True, eq=False)
class Histories:
    """Deployment histories on tau, up to and including the lock-up instant (v, w over L)."""

    tau: np.ndarray
    theta: np.ndarray
    v: np.ndarray
    w: np.ndarray


FRAGILE_MARGIN = 0.01
"""rad: a maximum of theta this close below pi/2 before the lock-up makes the first passage
fragile.  Ten times the default Exudyn answer's theta error (~1e-3 rad, docs/models.md), so a
change of discretisation or of the parameters that is small for every other output can turn
that maximum into the crossing: tau_D then jumps by a large part of a flexural period."""


def fragile_passage(h: Histories, margin: float = FRAGILE_MARGIN) -> Caveat | None:
    """A warning when theta had a local maximum within ``margin`` below pi/2 before it crossed
    (the nearest such miss), else None.  Reads the sampled history: the samples' spacing must
    resolve the flexural ripple (every engine's histories do)."""
    th = np.asarray(h.theta)
    if len(th) < 3:
        return None
    i = np.flatnonzero((th[1:-1] >= th[:-2]) & (th[1:-1] > th[2:])) + 1      # interior maxima
    i = i[(th[i] < np.pi / 2) & (np.pi / 2 - th[i] < margin)]
    if len(i) == 0:
        return None
    j = i[np.argmax(th[i])]
    gap = float(np.pi / 2 - th[j])
    return Caveat(Concern.FRAGILE_PASSAGE,
                  f"fragile first passage: theta came within {gap:.2g} rad of pi/2 at tau = {h.tau[j]:.4g} "
                  f"before it crossed (margin {margin:g} rad); a small change of discretisation or parameters "
                  "can move tau_D by a large part of a flexural period", tau=float(h.tau[j]), margin=gap)


MAX_PERIODS = 100.0
"""Longest post-lock-up window, in periods of the locked boom's first mode (every engine)."""


def check_periods(name: str, periods) -> float:
    """A post-lock window: > 0 and at most MAX_PERIODS (the modal peak search resolves every mode
    kept over the window and Exudyn steps through it, so the cost grows with it)."""
    periods = positive(name, periods)
    if periods > MAX_PERIODS:
        raise ParameterError(f"{name} must be <= {MAX_PERIODS:g} periods, got {periods}")
    return periods


WINDOW_RESOLUTION = 1e-9
"""The shortest post-lock window as a fraction of the lock-up time: its 2001 samples must stand
~1000 round-offs of tau_D apart (a window of 3e-300, --post-lock 1e-300, gave samples all equal to
tau_D; k = 1e-150 made the locked boom's period 3e-75)."""


def check_window(case: Case, periods: float) -> float:
    """A post-lock window every engine can sample beside tau_D: periods of the locked boom's first
    mode (Rayleigh's estimate, within 3 %) at least WINDOW_RESOLUTION of the rigid lock-up time."""
    from .case import rigid_tau_D
    from .cost import rayleigh_frequency

    window = check_periods("post_lock_periods", periods) * 2 * math.pi / rayleigh_frequency(case)
    if window < WINDOW_RESOLUTION * rigid_tau_D(case.zeta):
        raise ParameterError(f"post_lock_periods = {periods:g} of the locked boom's first mode is a window of "
                             f"{window:.3g} in tau (k = {case.k:g}, m_T = {case.m_T:g}), below what tau resolves beside "
                             f"the lock-up time (~{rigid_tau_D(case.zeta):.3g}): more periods, or a larger k")
    return window


@dataclass(frozen=True, eq=False)
class PostLock:
    """Post-lock-up root bending moment M_R(tau) / (EI/L), tau measured from the start of deployment."""

    tau: np.ndarray
    M_R: np.ndarray
    M_R_peak: float       # max |M_R| over the window
    window: float         # window length in tau, after tau_D
    info: dict = field(default_factory=dict)


@dataclass(frozen=True, eq=False)
class Deployment:
    """What an engine returns for one case.  ``failure`` says why a FAILED run failed (None
    otherwise); ``errors`` the estimated errors of the scalars (None: not estimated);
    ``warnings`` what the user should know beside the status; ``info`` the engine's own record
    (discretisation, solver counts)."""

    case: Case
    model: str
    status: Status
    reason: str
    tau_D: float = math.nan
    w_lock: float = math.nan
    theta_dot_lock: float = math.nan
    v_lock: float = math.nan
    histories: Histories | None = None
    post_lock: PostLock | None = None
    info: dict = field(default_factory=dict)
    failure: Failure | None = None
    errors: Errors | None = None
    warnings: tuple[Caveat, ...] = ()

    @property
    def locked(self) -> bool:
        return self.status is Status.LOCKED

    @property
    def transient(self) -> bool:
        """A failure that may not recur on the same input (not cached by sweeps)."""
        return self.failure is not None and self.failure.transient

    def value(self, q: str) -> float:
        """Scalar ``q`` of QUANTITIES: M_R_peak from the post-lock phase (nan without one), the
        others the fields of that name."""
        if q == "M_R_peak":
            return self.post_lock.M_R_peak if self.post_lock is not None else math.nan
        return getattr(self, q)

    def summary(self) -> dict:
        """Scalars of the result with the case, the engine and the versions that made them."""
        from . import provenance

        out = {"model": self.model, "status": self.status.value, "reason": self.reason,
               "tau_D": _num(self.tau_D), "w_lock": _num(self.w_lock),
               "theta_dot_lock": _num(self.theta_dot_lock), "v_lock": _num(self.v_lock),
               "M_R_peak": _num(self.value("M_R_peak")),    # null without a post-lock phase
               "failure": None if self.failure is None else self.failure.value}
        if self.post_lock is not None:
            out["post_lock_window"] = self.post_lock.window
            out.update({f"post_lock_{k}": v for k, v in self.post_lock.info.items()})
        out["errors"] = None if self.errors is None else self.errors.as_dict()
        out["warnings"] = [w.as_dict() for w in self.warnings]
        out["case"] = self.case.as_dict()
        out["info"] = dict(self.info)
        out["provenance"] = provenance.stamp()
        return out


def _num(x: float):
    """JSON has no nan: an absent value is written as null."""
    return None if x is None or not math.isfinite(x) else float(x)


# --- a scenario's run (boomdeploy.scenario; computed by models/outputs.py) ------------------------

@dataclass(frozen=True)
class LockUp:
    """Boom ``boom`` reached its lock angle relative to the hub at ``time``, turning at
    ``theta_dot``, its tip deflection ``w`` (root frame, not over L)."""

    boom: int
    time: float
    theta_dot: float
    w: float


KINDS = {"theta": None, "theta_dot": "rate", "w": "length", "tip_x_hub": "length", "tip_y_hub": "length",
         "M_root": "moment", "M_latch": "moment", "hub_x": "length", "hub_y": "length", "hub_angle": None,
         "kinetic_energy": "energy", "strain_energy": "energy", "spring_energy": "energy",
         "P_x": "linear_momentum", "P_y": "linear_momentum", "H": "angular_momentum"}
"""Every output of a scenario's run (models/outputs.py) by base name, with the kind of unit that
makes it nondimensional (boomdeploy.units.unit; None: an angle)."""


@dataclass(frozen=True, eq=False)
class Shape:
    """Node positions (x, y, world frame) of boom ``boom`` at time ``t``."""

    t: float
    boom: int
    x: np.ndarray
    y: np.ndarray


@dataclass(frozen=True, eq=False)
class ScenarioResult:
    """A scenario's run: status, the lock-ups in order, histories on ``t`` (``stage``: 0 before the
    first lock-up, 1 after it, ...; a lock-up instant appears at the end of one stage and the
    start of the next), shapes, and the run's record (``info``)."""

    scenario: Scenario
    status: Status
    reason: str
    t: np.ndarray
    stage: np.ndarray
    series: dict
    lockups: tuple = ()
    shapes: tuple = ()
    failure: Failure | None = None
    info: dict = field(default_factory=dict)
    warnings: tuple[Caveat, ...] = ()

    def scale(self, name: str) -> float:
        """One nondimensional unit of output ``name`` in the scenario's units (its Scales)."""
        return self.scenario.scales.unit(KINDS[name.split("[")[0]])

    def columns(self, nondimensional: bool = False) -> dict:
        """{"t": ..., "stage": ..., name: ...} as arrays (nondimensional: over the Scales)."""
        k = self.scenario.scales.time if nondimensional else 1.0
        out = {"t": self.t / k, "stage": self.stage}
        out.update({n: v / (self.scale(n) if nondimensional else 1.0) for n, v in self.series.items()})
        return out

    def sampled(self, every: float) -> "ScenarioResult":
        """The same result with its histories kept at the first step of each interval ``every``
        (in the scenario's time unit) and at every stage's first and last step, so each lock-up
        instant stays in; lock-ups, shapes and the rest are unchanged.  The solver's steps are
        what a summary reads: take the summary of the full result."""
        every = positive("every", every)
        t, stage = self.t, self.stage
        if len(t) == 0:
            return self
        bin_ = np.floor((t - t[0]) / every)
        keep = np.ones(len(t), dtype=bool)
        keep[1:] = bin_[1:] > bin_[:-1]
        keep[1:] |= stage[1:] != stage[:-1]
        keep[:-1] |= stage[:-1] != stage[1:]
        keep[-1] = True
        return replace(self, t=t[keep], stage=stage[keep], series={n: v[keep] for n, v in self.series.items()})

    def to_frame(self, nondimensional: bool = False):
        """The histories as a pandas DataFrame (pandas is optional: ``columns()`` needs none)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("to_frame() needs pandas (pip install pandas); columns() gives the same "
                              "arrays without it") from None
        return pd.DataFrame(self.columns(nondimensional))

    def summary(self, nondimensional: bool = False) -> dict:
        """Per output its min, max, the times of both and its final value; the lock-ups; status;
        ``units``: "scenario" (the scenario's own, SI for an SI scenario) or "nondimensional"
        (over its Scales)."""
        cols = self.columns(nondimensional)
        t = cols.pop("t")
        cols.pop("stage")
        out = {}
        for name, v in cols.items():
            ok = np.isfinite(v)
            if not ok.any():
                out[name] = None
                continue
            i, j = np.flatnonzero(ok)[np.argmin(v[ok])], np.flatnonzero(ok)[np.argmax(v[ok])]
            out[name] = {"min": float(v[i]), "t_min": float(t[i]), "max": float(v[j]), "t_max": float(t[j]),
                         "final": float(v[ok][-1])}
        k = self.scenario.scales.time if nondimensional else 1.0
        return {"scenario": self.scenario.name, "units": "nondimensional" if nondimensional else "scenario",
                "status": self.status.value, "reason": self.reason,
                "failure": None if self.failure is None else self.failure.value,
                "lockups": [{"boom": x.boom, "t": float(x.time / k), "theta_dot": float(x.theta_dot * k),
                             "w": float(x.w / (self.scenario.scales.length if nondimensional else 1.0))}
                            for x in self.lockups],
                "outputs": out, "warnings": [w.as_dict() for w in self.warnings],
                "info": {k_: v for k_, v in self.info.items() if not isinstance(v, list)}}
