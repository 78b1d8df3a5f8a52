"""The parts of a scenario: hubs, root drives and latches, each kind one frozen dataclass with its
``kind`` word (the TOML ``kind = ...``) in its registry (HUBS, DRIVES, LATCHES), its ``check``
and what the model needs to know of it declared as class attributes."""
from __future__ import annotations

import inspect
import math
from dataclasses import dataclass
from typing import Callable, Union

import numpy as np

from ..checks import ParameterError, nonnegative, positive, real
from ..units import sized
from .laws import Expression

ANGLE_LIMIT = 2 * math.pi * 1e3
"""rad: the largest |angle| of a spring's neutral or a stop (a thousand turns).  theta is followed
continuously (whole turns added to atan2's), so an angle A carries round-off eps A, here at most
1.4e-12 rad, 1e-9 of the default stop width."""

STOP_WIDTH_MIN = 1e-9
"""rad: the narrowest stop ramp, 1e3 times the round-off of theta at ANGLE_LIMIT: a narrower one
is a jump in stiffness that Newton cannot see (its ramp is below theta's last digits)."""


def _angle(name: str, value) -> float:
    x = real(name, value)
    if abs(x) > ANGLE_LIMIT:
        raise ParameterError(f"{name} must be within +-{ANGLE_LIMIT:.6g} rad (a thousand turns), got {x:g}")
    return x


def _expression(obj, name, variables, where):
    value = getattr(obj, name)
    if not isinstance(value, Expression):
        object.__setattr__(obj, name, Expression(value, variables, f"{where}.{name}"))


def vector(name, value, unit=False):
    """``value`` as a pair of floats (x, y), normalised to length 1 with ``unit``, or a
    ParameterError naming ``name``."""
    try:
        x, y = (real(name, c) for c in value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a pair of numbers, got {value!r}") from None
    if unit:
        n = math.hypot(x, y)
        if n == 0:
            raise ParameterError(f"{name} must be a nonzero vector, got {value!r}")
        if abs(n - 1.0) > 4 * np.finfo(float).eps:   # a unit vector already stays as it is: normalising
            x, y = x / n, y / n                        # again moves its last bit (a TOML round trip did)
    return (x, y)


# --- hubs -------------------------------------------------------------------------------------
#
# Every hub kind declares whether it is ``constrained``: whether its motion is a constraint the
# solver must solve (a slide, a prescribed path; an explicit method solves none).

@dataclass(frozen=True)
class FixedHub:
    """The hub does not move (the memo's m_R = inf)."""

    kind = "fixed"
    constrained = False

    def check(self, where="hub"):
        pass


@dataclass(frozen=True)
class GuidedHub:
    """A hub of ``mass`` that slides along ``direction`` without turning (the memo's half hub)."""

    mass: float
    direction: tuple = (0.0, 1.0)
    kind = "guided"
    constrained = True

    def check(self, where="hub"):
        object.__setattr__(self, "mass", sized(positive, f"{where}.mass", self.mass))
        object.__setattr__(self, "direction", vector(f"{where}.direction", self.direction, unit=True))


@dataclass(frozen=True)
class FreeHub:
    """A rigid hub free in the plane (x, y, rotation) with its ``mass`` and ``inertia`` about its
    reference point (its centre of mass)."""

    mass: float
    inertia: float
    kind = "free"
    constrained = False

    def check(self, where="hub"):
        object.__setattr__(self, "mass", sized(positive, f"{where}.mass", self.mass))
        object.__setattr__(self, "inertia", sized(positive, f"{where}.inertia", self.inertia))


@dataclass(frozen=True)
class PrescribedHub:
    """A hub moved along prescribed x(t), y(t) and angle(t) (functions or expressions in t).
    Velocities at t = 0 are taken from the functions by central differences."""

    x: Union[str, Callable] = "0"
    y: Union[str, Callable] = "0"
    angle: Union[str, Callable] = "0"
    kind = "prescribed"
    constrained = True

    def check(self, where="hub"):
        for name in ("x", "y", "angle"):
            _expression(self, name, ("t",), where)
            getattr(self, name)(0.0)


Hub = Union[FixedHub, GuidedHub, FreeHub, PrescribedHub]
HUBS = {c.kind: c for c in (FixedHub, GuidedHub, FreeHub, PrescribedHub)}


# --- root drives ------------------------------------------------------------------------------
#
# Every drive gives its torque ``torque_at(theta, theta_dot, t, state, lock_angle)`` in the theta
# sense (the assembly runs SpringDrive as Exudyn's C++ connector, the others through torque_at in
# Python) and its potential energy ``potential(theta, lock_angle)`` (zero for the drives that have
# none: a torque's or a law's work is the user's to add).

@dataclass(frozen=True)
class BoomState:
    """What a drive law may read of its own boom besides theta, theta_dot and t, in the scenario's
    units, at the state where Exudyn evaluates the law (a Newton iterate of the current step):

    - ``w``: tip deflection in the root frame (the memo's w, *not* over L: (r_tip - r_root) . e2,
      e2 the normal of the root tangent, positive when the tip lags the root's rotation; the
      outputs' ``w[i]``), ``w_dot`` its rate;
    - ``M_root``: root bending moment EI kappa(0) in the theta sense (the outputs' ``M_root[i]``).
    """

    w: float = 0.0
    w_dot: float = 0.0
    M_root: float = 0.0


REST = BoomState()
"""The straight boom at rest relative to the hub (the start of every deployment)."""

LAW_VARIABLES = ("theta", "theta_dot", "t", "w", "w_dot", "M_root")
"""The names an expression law may use (BoomState's fields after theta, theta_dot, t)."""


@dataclass(frozen=True)
class SpringDrive:
    """Preloaded linear spring-damper: T = stiffness (neutral - theta) - damping theta_dot, with
    ``neutral`` the angle where the spring is relaxed (None: the lock angle, as in the memo).
    theta_dot is the rate relative to the hub."""

    stiffness: float
    damping: float = 0.0
    neutral: float | None = None
    kind = "spring"

    def check(self, where):
        object.__setattr__(self, "stiffness", sized(nonnegative, f"{where}.stiffness", self.stiffness))
        object.__setattr__(self, "damping", sized(nonnegative, f"{where}.damping", self.damping))
        if self.neutral is not None:
            object.__setattr__(self, "neutral", _angle(f"{where}.neutral", self.neutral))

    def relaxed(self, lock_angle: float) -> float:
        return lock_angle if self.neutral is None else self.neutral

    def torque_at(self, theta, theta_dot, t, state, lock_angle):
        return self.stiffness * (self.relaxed(lock_angle) - theta) - self.damping * theta_dot

    def potential(self, theta, lock_angle):
        return 0.5 * self.stiffness * (self.relaxed(lock_angle) - np.asarray(theta, dtype=float)) ** 2


@dataclass(frozen=True)
class TorqueDrive:
    """A constant root torque (theta sense)."""

    torque: float
    kind = "torque"

    def check(self, where):
        object.__setattr__(self, "torque", sized(real, f"{where}.torque", self.torque))

    def torque_at(self, theta, theta_dot, t, state, lock_angle):
        return self.torque

    def potential(self, theta, lock_angle):
        return np.zeros_like(np.asarray(theta, dtype=float))


@dataclass(frozen=True)
class LawDrive:
    """A user law in the theta sense: T = law(theta, theta_dot, t, state) - damping theta_dot.

    theta and theta_dot are relative to the hub, t the scenario's time, ``state`` the boom's own
    BoomState (w, w_dot, M_root), all in the scenario's units.  An expression string may use
    theta, theta_dot, t, w, w_dot and M_root (``LAW_VARIABLES``); a Python function takes
    (theta, theta_dot, t), or (theta, theta_dot, t, state) to read the BoomState.

    The damping rule is explicit: ``damping`` acts on theta_dot on top of the law (0: the law has
    all the damping it needs).  The memo's builder puts the Case's damper c = 2 zeta kbar there
    (models.build.scenario_of), so ``Case.zeta`` counts with a spring law too.

    Exudyn calls the law inside every Newton iteration: it must be real and smooth (continuous first
    derivatives) where Newton looks, which includes angles a little beyond the lock angle, so
    ``(pi/2 - theta)**1.5`` (complex past pi/2) is refused at run time with the law named;
    ``abs(pi/2 - theta)**1.5`` or ``copysign(...)`` forms are what Newton needs.  Exudyn's Jacobian
    of the drive covers the root's coordinates only: a law that reads the BoomState is differentiated
    in theta and theta_dot alone (a modified Newton), so keep its dependence on w gentle."""

    law: Union[str, Callable]
    damping: float = 0.0
    kind = "law"

    def check(self, where):
        if not isinstance(self.law, Expression):
            variables = LAW_VARIABLES
            if callable(self.law):
                variables = ("theta", "theta_dot", "t", "state")[:4 if _takes_four(self.law) else 3]
            object.__setattr__(self, "law", Expression(self.law, variables, f"{where}.law"))
        object.__setattr__(self, "damping", sized(nonnegative, f"{where}.damping", self.damping))

    @property
    def uses_state(self) -> bool:
        """Whether the law reads the BoomState (the assembly computes it only then)."""
        return any(self.law.uses(n) for n in ("state",) + LAW_VARIABLES[3:])

    def torque_at(self, theta, theta_dot, t, state=REST, lock_angle=None):
        v = self.law.variables
        if v[-1] == "state":
            value = self.law(theta, theta_dot, t, state)
        elif len(v) == 3:
            value = self.law(theta, theta_dot, t)
        else:
            value = self.law(theta, theta_dot, t, state.w, state.w_dot, state.M_root)
        return value - self.damping * theta_dot

    def potential(self, theta, lock_angle):
        return np.zeros_like(np.asarray(theta, dtype=float))


def _takes_four(f) -> bool:
    """Whether function f takes a fourth positional argument (the BoomState)."""
    try:
        params = inspect.signature(f).parameters.values()
    except (TypeError, ValueError):
        return False
    kinds = [p.kind for p in params]
    if inspect.Parameter.VAR_POSITIONAL in kinds:
        return False
    return sum(k in (inspect.Parameter.POSITIONAL_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD) for k in kinds) >= 4


@dataclass(frozen=True)
class StopDrive:
    """A one-sided stop at theta = ``angle``: no torque until the boom reaches it, then a stiff
    contact that only pushes back (a penalty spring-damper; ``side`` +1: the stop holds
    theta <= angle, the boom deploying into it; -1: theta >= angle).

    With the penetration p = side (theta - angle) and a ramp s(p) = 0 (p <= 0), p^2 / (2 width)
    (0 < p < width), p - width/2 (p >= width), the torque is T = -side max(0, stiffness s(p) +
    damping s'(p) p_dot).  Why this form (what Newton needs): the spring force and its stiffness
    are continuous in theta (s is C1, its stiffness grows from 0 to ``stiffness`` over ``width``
    rad), the damper fades in with the same ramp s'(p) so that nothing jumps at first contact, and
    the max() that keeps the contact from pulling, active only while the boom leaves the stop
    faster than the spring pushes, is continuous with a corner in theta_dot alone.  At rest in the
    stop under a torque T0 the boom sits at p = T0 / stiffness + width / 2 (for T0 >= stiffness
    width / 2).  Its potential energy is stiffness S(p), S' = s."""

    angle: float
    stiffness: float
    damping: float = 0.0
    width: float = 1e-3
    side: int = 1
    kind = "stop"

    def check(self, where):
        object.__setattr__(self, "angle", _angle(f"{where}.angle", self.angle))
        object.__setattr__(self, "stiffness", sized(positive, f"{where}.stiffness", self.stiffness))
        object.__setattr__(self, "damping", sized(nonnegative, f"{where}.damping", self.damping))
        object.__setattr__(self, "width", sized(positive, f"{where}.width", self.width))
        if self.width < STOP_WIDTH_MIN:
            raise ParameterError(f"{where}.width must be >= {STOP_WIDTH_MIN:g} rad, got {self.width:g}")
        if self.side not in (1, -1) or isinstance(self.side, bool):
            raise ParameterError(f"{where}.side must be +1 (theta <= angle) or -1 (theta >= angle), got {self.side!r}")

    def torque_at(self, theta, theta_dot, t=0.0, state=REST, lock_angle=None):
        p, p_dot, d = self.side * (theta - self.angle), self.side * theta_dot, self.width
        if p <= 0.0:
            return 0.0
        s, gate = (p * p / (2 * d), p / d) if p < d else (p - d / 2, 1.0)
        return -self.side * max(0.0, self.stiffness * s + self.damping * gate * p_dot)

    def potential(self, theta, lock_angle=None):
        p, d = np.maximum(self.side * (np.asarray(theta, dtype=float) - self.angle), 0.0), self.width
        return self.stiffness * np.where(p < d, p**3 / (6 * d), d**2 / 6 + (p - d) * p / 2)


@dataclass(frozen=True)
class NoDrive:
    """No root torque (a free pin until the latch, or a boom clamped from the start)."""

    kind = "none"

    def check(self, where):
        pass

    def torque_at(self, theta, theta_dot, t, state, lock_angle):
        return 0.0

    def potential(self, theta, lock_angle):
        return np.zeros_like(np.asarray(theta, dtype=float))


Drive = Union[SpringDrive, TorqueDrive, LawDrive, StopDrive, NoDrive]
DRIVES = {c.kind: c for c in (SpringDrive, TorqueDrive, LawDrive, StopDrive, NoDrive)}
"""A boom's ``drive`` is one of these or a tuple of them, whose torques add (e.g. a torque drive and
a stop)."""


# --- latches ----------------------------------------------------------------------------------
#
# Every latch kind declares whether it is ``constrained``: whether it engages as a constraint the
# solver must solve (an explicit method solves none).

@dataclass(frozen=True)
class RigidLatch:
    """At lock-up the root's rotation relative to the hub is constrained; a perfectly plastic impact
    (the velocities jump to the mass-orthogonal projection onto the locked constraints); the
    boom's drives are switched off."""

    kind = "rigid"
    constrained = True

    def check(self, where):
        pass


@dataclass(frozen=True)
class SpringLatch:
    """A torsional spring-damper, relaxed at the lock angle, engaged at lock-up without a jump;
    the drive is switched off."""

    stiffness: float
    damping: float = 0.0
    kind = "spring"
    constrained = False

    def check(self, where):
        object.__setattr__(self, "stiffness", sized(positive, f"{where}.stiffness", self.stiffness))
        object.__setattr__(self, "damping", sized(nonnegative, f"{where}.damping", self.damping))


@dataclass(frozen=True)
class NoLatch:
    """Lock-up is recorded as an event; nothing engages and the drive stays on."""

    kind = "none"
    constrained = False

    def check(self, where):
        pass


Latch = Union[RigidLatch, SpringLatch, NoLatch]
LATCHES = {c.kind: c for c in (RigidLatch, SpringLatch, NoLatch)}
