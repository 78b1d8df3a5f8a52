"""A scenario: a hub and any number of booms, each with its root drive, lock-up and latch.

The memo's case (boomdeploy.case.Case) is one scenario: two equal booms on the y axis, preloaded
root springs, rigid latches at theta = pi/2 (``boomdeploy.models.memo_scenario``).  Any other
configuration is written here, in Python or in a TOML file (``read``/``write``/``loads``/``dumps``).

Units are the user's, consistent (SI, or the memo's scaled units L = EI = 1, omega_p = 1);
``Scales`` says how outputs are made nondimensional (time, length, moment).

Geometry (plane x, y; angles counter-clockwise from +x):
- the hub's frame has its origin at the hub's reference point and turns with the hub angle;
- a boom's root sits at ``root`` in the hub frame and points along ``direction`` (hub frame) at the
  start; it turns about its root in its ``sense`` (+1 counter-clockwise, -1 clockwise) by theta,
  measured *relative to the hub*; it locks up when theta reaches ``lock_angle`` (the memo's pi/2;
  0 means clamped from the start).  Root drive torques are in the theta sense.

Functions of time and laws are either Python callables or expression strings (the form a TOML
file holds) over the names listed in ``NAMES`` plus their variables, e.g.
``"0.4*(t**2/2 + (15/(2*pi))**2*(cos(2*pi*t/15) - 1)) if t <= 15 else 6*t - 45"``, evaluated in
floating point; each evaluation is timed (``Solver.law_time_limit``).  Parameter ranges:
docs/schema.md, "Scenario files".
"""
from __future__ import annotations

import ast
import inspect
import math
import numbers
import os
import signal
import stat
import sys
import threading
import tomllib
from contextlib import contextmanager
from dataclasses import MISSING, dataclass, field, fields
from typing import Callable, Union

import numpy as np

from .case import ParameterError, nonnegative, positive, real, unit

NAMES = {name: getattr(math, name) for name in
         ("pi", "e", "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "exp",
          "log", "sqrt", "hypot", "copysign", "fabs", "floor", "ceil")}
NAMES.update(abs=abs, min=min, max=max)
"""What an expression may use besides its variables: math's functions and pi, abs, min, max."""


class ScenarioError(ParameterError):
    """Bad input in a scenario that is found when a run starts or runs, not when it is made (the
    CLI names the scenario file before it)."""


class LawFailure(ScenarioError):
    """A law (a drive's, a prescribed hub's) that failed where a run evaluated it: bad input that
    only running it finds."""


LAW_TIME_LIMIT = 5.0
"""s: the default ``solver.law_time_limit``, the longest one evaluation of a law may take.  The
slowest law of the tests (a Python law reading the BoomState) takes ~20 us; 5 s is 1e5 times more,
and a run makes ~10 evaluations a step."""


LAW_TIME_LIMIT_MAX = 1e6
"""s: the largest law_time_limit (11 days; signal.setitimer's seconds must fit its timeval)."""


class _Overtime(BaseException):
    """Raised by SIGALRM inside a law that ran past the time limit (a BaseException: a law's own
    ``except Exception`` does not swallow it)."""


class _LawClock:
    """The state of law evaluation in the main thread: the time limit in force (None: none,
    ``law_time_limit``), whether a law is being evaluated now (where run.Sigint raises
    KeyboardInterrupt at once), and whether a Ctrl-C is pending (the next law raises it at once)."""

    limit: float | None = None
    busy: bool = False
    interrupted: bool = False


_CLOCK = _LawClock()


def evaluating() -> bool:
    """Whether a law is being evaluated now (in this process's main thread)."""
    return _CLOCK.busy


def interrupt(pending: bool) -> None:
    """Mark a Ctrl-C as pending (run.Sigint, while Exudyn runs), so that every law evaluated until
    it is cleared raises KeyboardInterrupt at once instead of running."""
    _CLOCK.interrupted = pending


def _alarm(signum, frame):
    if _CLOCK.busy:
        raise _Overtime


@contextmanager
def law_time_limit(limit: float):
    """Within it, each law evaluation that takes longer than ``limit`` seconds is a LawFailure
    naming it: SIGALRM (signal.setitimer) interrupts the law where it runs Python code.  Only in
    the main thread and where nobody else uses SIGALRM (elsewhere there is no limit)."""
    mine = signal.getsignal(signal.SIGALRM) is _alarm
    if threading.current_thread() is not threading.main_thread() or not (
            mine or (signal.getsignal(signal.SIGALRM) == signal.SIG_DFL and signal.getitimer(signal.ITIMER_REAL)[0] == 0)):
        yield
        return
    before, previous = signal.signal(signal.SIGALRM, _alarm), _CLOCK.limit
    _CLOCK.limit = limit
    try:
        yield
    finally:
        _CLOCK.limit = previous
        signal.signal(signal.SIGALRM, before)


def _pow(a, b):
    """a ** b of an expression, in floating point: an integer power such as 10**10**10 would build
    a number of 1e10 digits (4 GB, hours); a float one overflows at once (inf, refused as not
    finite).  (-8) ** (1/3) stays Python's complex number, refused as such."""
    try:
        return float(a) ** float(b)
    except OverflowError:
        return math.copysign(math.inf, float(a)) if float(b) % 2 == 1 else math.inf
    except ZeroDivisionError:   # 0.0 ** -1: a pole, not a number
        return math.inf


_OPERATORS = (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.FloorDiv, ast.Mod, ast.Pow, ast.UAdd, ast.USub, ast.Not,
              ast.And, ast.Or, ast.Eq, ast.NotEq, ast.Lt, ast.LtE, ast.Gt, ast.GtE)
_NODES = (ast.Expression, ast.BinOp, ast.UnaryOp, ast.BoolOp, ast.Compare, ast.IfExp, ast.Call, ast.Name, ast.Load,
          ast.Constant) + _OPERATORS
"""What an expression is made of: arithmetic, comparisons, conditionals, calls of NAMES, numbers.
No attributes, subscripts, containers, comprehensions, strings or bit operations: none is a
formula of floats, and each is a way to build huge objects or reach beyond NAMES."""


class _Floats(ast.NodeTransformer):
    """Every value a float: numbers, the results of comparisons, ``not`` and calls (floor and ceil
    return integers, True + True is one), and every power float's (``_pow``).  So no Python
    integer arises, and each operation of an expression takes a bounded time."""

    @staticmethod
    def _float(node):
        return ast.copy_location(ast.Call(ast.Name("_float", ast.Load()), [node], []), node)

    def visit_Constant(self, node):
        return ast.copy_location(ast.Constant(float(node.value)), node)

    def visit_Compare(self, node):
        self.generic_visit(node)
        return self._float(node)

    def visit_Call(self, node):
        self.generic_visit(node)
        return self._float(node)

    def visit_UnaryOp(self, node):
        self.generic_visit(node)
        return self._float(node) if isinstance(node.op, ast.Not) else node

    def visit_BinOp(self, node):
        self.generic_visit(node)
        if isinstance(node.op, ast.Pow):
            return ast.copy_location(ast.Call(ast.Name("_pow", ast.Load()), [node.left, node.right], []), node)
        return node


def _shown(source: str) -> str:
    """An expression's text in a message: its repr, cut to 120 characters."""
    text = repr(source)
    return text if len(text) <= 120 else f"{text[:100]}...' ({len(source)} characters)"


EXPRESSION_LIMIT = 10_000
"""characters: the longest expression a scenario takes.  A law or a hub motion is a formula (the
examples' are under 100 characters); parsing and checking 3 MB of one took 22 s in C code that a
Ctrl-C cannot interrupt."""


def _compile(source: str, variables, where: str):
    """The code of expression ``source``, checked (``_NODES``, NAMES and ``variables`` only) and
    made float (``_Floats``); a ParameterError naming ``where`` for anything else."""
    if len(source) > EXPRESSION_LIMIT:
        raise ParameterError(f"{where}: the expression is {len(source)} characters long, more than the "
                             f"{EXPRESSION_LIMIT} a formula takes (write a Python law for more)")
    try:
        tree = ast.parse(source, where, "eval")
    except SyntaxError as err:
        raise ParameterError(f"{where}: not an expression: {_shown(source)} ({err.msg})") from None
    except (RecursionError, MemoryError):   # nested too deep for the parser
        raise ParameterError(f"{where}: the expression is nested too deeply ({len(source)} characters)") from None
    names = set()
    for node in ast.walk(tree):    # iterative: no recursion limit
        if not isinstance(node, _NODES):
            raise ParameterError(f"{where}: {type(node).__name__} is not allowed in an expression ({_shown(source)}): "
                                 "numbers, + - * / // % **, comparisons, and/or/not, x if c else y, and calls "
                                 "of math's functions only")
        if isinstance(node, ast.Constant) and (isinstance(node.value, complex) or
                                               not isinstance(node.value, (int, float))):
            raise ParameterError(f"{where}: {node.value!r} is not a real number, in {_shown(source)}")
        if isinstance(node, ast.Constant) and isinstance(node.value, int) and abs(node.value) > sys.float_info.max:
            raise ParameterError(f"{where}: a number of {len(str(node.value))} digits is beyond a float's range, "
                                 f"in {_shown(source)}")
        if isinstance(node, ast.Call) and (not isinstance(node.func, ast.Name) or node.func.id not in NAMES
                                           or node.keywords):
            raise ParameterError(f"{where}: only math's functions may be called, by name, without keywords, "
                                 f"in {_shown(source)}")
        if isinstance(node, ast.Name):
            names.add(node.id)
    unknown = names - set(NAMES) - set(variables)
    if unknown:
        raise ParameterError(f"{where}: unknown name(s) {sorted(unknown)} in {_shown(source)}; "
                             f"allowed: {', '.join(variables)} and math's functions")
    try:
        return compile(ast.fix_missing_locations(_Floats().visit(tree)), where, "eval"), frozenset(names)
    except (RecursionError, MemoryError):
        raise ParameterError(f"{where}: the expression is nested too deeply ({len(source)} characters)") from None


@dataclass(frozen=True)
class Expression:
    """A formula over ``variables`` (an expression string, or a Python callable taking them in order).

    The string is compiled once, in floating point (``_compile``); ``__call__`` evaluates it and
    returns a finite real float, or raises LawFailure naming ``where`` (e.g. ``boom[1].drive.law``),
    the values it was called with and what went wrong: a law that turns complex, is not finite,
    raises, or runs past the time limit in force (``law_time_limit``) says which law it was."""

    source: Union[str, Callable]
    variables: tuple
    where: str

    def __post_init__(self):
        if callable(self.source):
            code, names = None, frozenset(self.variables)
        elif isinstance(self.source, str):
            code, names = _compile(self.source, self.variables, self.where)
        else:
            raise ParameterError(f"{self.where} must be an expression string or a function, got {self.source!r}")
        object.__setattr__(self, "_code", code)
        object.__setattr__(self, "_names", names)

    def __call__(self, *values) -> float:
        if _CLOCK.interrupted:
            raise KeyboardInterrupt
        outer, limit = _CLOCK.busy, _CLOCK.limit
        armed = limit is not None and not outer
        try:
            try:
                _CLOCK.busy = True
                if armed:
                    signal.setitimer(signal.ITIMER_REAL, limit)
                if self._code is None:
                    out = self.source(*values)
                else:
                    out = eval(self._code, {"__builtins__": {}, "_pow": _pow, "_float": float, **NAMES},
                               dict(zip(self.variables, values)))
                if isinstance(out, (str, bytes)):   # float("1") would take text for a number
                    raise TypeError(f"it returned text, {out!r}, not a number")
                x = float(out)
            finally:   # an alarm up to here is caught below; from here on it finds busy False and does nothing
                _CLOCK.busy = outer
                if armed:
                    signal.setitimer(signal.ITIMER_REAL, 0)
        except _Overtime:
            raise LawFailure(f"{self.where} = {self.describe()} took longer than solver.law_time_limit = {limit:g} s "
                             f"(one evaluation) at {self._at(values)}{self._when(values)}") from None
        except Exception as err:   # a law's own failure: name the law and where it was evaluated
            raise LawFailure(f"{self.where} = {self.describe()} failed at {self._at(values)}: "
                             f"{type(err).__name__}: {err}{self._when(values)}") from None
        if not math.isfinite(x):
            raise LawFailure(f"{self.where} = {self.describe()} is {x} at {self._at(values)}{self._when(values)}")
        if abs(x) > MAGNITUDE:   # a torque or a position the model's products cannot carry (MAGNITUDE)
            raise LawFailure(f"{self.where} = {self.describe()} is {x:g}, beyond +-{MAGNITUDE:g}, at "
                             f"{self._at(values)}{self._when(values)}")
        return x

    def _read(self, values) -> list:
        """(name, value) of what the formula read (a string reads only its names: a state it does
        not use is not computed, so it is not shown); t for a formula that reads nothing."""
        read = [(n, v) for n, v in zip(self.variables, values) if self.uses(n)]
        return read or [(n, v) for n, v in zip(self.variables, values) if n == "t"]

    def _at(self, values) -> str:
        """The values the formula read, -0 as 0."""
        return ", ".join(f"{n} = {v + 0.0:.6g}" if isinstance(v, (int, float)) else f"{n} = {v!r}"
                         for n, v in self._read(values)) or "its start"

    def _when(self, values) -> str:
        """The time of the evaluation, for a formula that does not read t (``_at`` shows it otherwise)."""
        t = dict(zip(self.variables, values)).get("t")
        return "" if t is None or "t" in dict(self._read(values)) else f" (at t = {t + 0.0:.6g})"

    def uses(self, name: str) -> bool:
        """Whether the formula reads variable ``name`` (a function: whether it takes it)."""
        return name in self.variables and name in self._names

    def describe(self) -> str:
        return _shown(self.source) if isinstance(self.source, str) else getattr(self.source, "__name__", "function")


MAGNITUDE = 1e38
"""The largest magnitude of a scenario's dimensional parameters (lengths, masses, inertias,
stiffnesses, dampers, torques, times, scales), and 1 / MAGNITUDE the smallest nonzero one.  The
model forms products and ratios of up to eight of them: the Newton residual's squared 2-norm
(EA / h q)^2, the iteration matrix's mass term rho h^3 / (beta dt^2) next to its stiffness EI / h^3,
the frequencies' squares EI / (rho A L^4), the energies u' M v.  With every factor within
10^(+-308/8) = 10^(+-38) each such product stays inside double precision's normal range
(2.2e-308 .. 1.8e308), so none overflows to inf or underflows to 0 (numpy's 'overflow' and
'invalid value' warnings, Exudyn's 'matrix is not factorized').  Ratios that can still be too
far apart for the solver (a step too long for the stiffest mode) are checked when a run starts
(models.outputs.check_request)."""

ANGLE_LIMIT = 2 * math.pi * 1e3
"""rad: the largest |angle| of a spring's neutral or a stop (a thousand turns).  theta is followed
continuously (whole turns added to atan2's), so an angle A carries round-off eps A, here at most
1.4e-12 rad, 1e-9 of the default stop width."""

STOP_WIDTH_MIN = 1e-9
"""rad: the narrowest stop ramp, 1e3 times the round-off of theta at ANGLE_LIMIT: a narrower one
is a jump in stiffness that Newton cannot see (its ramp is below theta's last digits)."""

N_EL_MAX = 2**31 - 1
"""The most elements a boom may have: Exudyn numbers its nodes and objects with 32-bit ints (the
cost guard, models.run.check_budget, refuses far fewer unless allow_expensive)."""

ROOT_LIMIT = 1e6
"""The largest distance of a boom's root from the hub's reference point, in lengths of that boom:
node positions are root + i h, and at 1e6 L they keep 10 digits of an element's length h
(eps 1e6 L / h = 2.2e-10 n_el)."""


def _sized(check, name: str, value) -> float:
    """``check(name, value)`` (case.positive, nonnegative or real), refused by name if nonzero and
    outside MAGNITUDE's range."""
    x = check(name, value)
    if x != 0 and not 1 / MAGNITUDE <= abs(x) <= MAGNITUDE:
        raise ParameterError(f"{name} must be within {1 / MAGNITUDE:g} .. {MAGNITUDE:g} in magnitude (or 0 where 0 "
                             f"is allowed): the products the model forms must stay within double precision, "
                             f"got {x:g}")
    return x


def _angle(name: str, value) -> float:
    x = real(name, value)
    if abs(x) > ANGLE_LIMIT:
        raise ParameterError(f"{name} must be within +-{ANGLE_LIMIT:.6g} rad (a thousand turns), got {x:g}")
    return x


def _expression(obj, name, variables, where):
    value = getattr(obj, name)
    if not isinstance(value, Expression):
        object.__setattr__(obj, name, Expression(value, variables, f"{where}.{name}"))


def _vector(name, value, unit=False):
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

@dataclass(frozen=True)
class FixedHub:
    """The hub does not move (the memo's m_R = inf)."""

    kind = "fixed"

    def check(self, where="hub"):
        pass


@dataclass(frozen=True)
class GuidedHub:
    """A hub of ``mass`` that slides along ``direction`` without turning (the memo's half hub)."""

    mass: float
    direction: tuple = (0.0, 1.0)
    kind = "guided"

    def check(self, where="hub"):
        object.__setattr__(self, "mass", _sized(positive, f"{where}.mass", self.mass))
        object.__setattr__(self, "direction", _vector(f"{where}.direction", self.direction, unit=True))


@dataclass(frozen=True)
class FreeHub:
    """A rigid hub free in the plane (x, y, rotation) with its ``mass`` and ``inertia`` about its
    reference point (its centre of mass)."""

    mass: float
    inertia: float
    kind = "free"

    def check(self, where="hub"):
        object.__setattr__(self, "mass", _sized(positive, f"{where}.mass", self.mass))
        object.__setattr__(self, "inertia", _sized(positive, f"{where}.inertia", self.inertia))


@dataclass(frozen=True)
class PrescribedHub:
    """A hub moved along prescribed x(t), y(t) and angle(t) (functions or expressions in t).
    Velocities at t = 0 are taken from the functions by central differences."""

    x: Union[str, Callable] = "0"
    y: Union[str, Callable] = "0"
    angle: Union[str, Callable] = "0"
    kind = "prescribed"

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
        object.__setattr__(self, "stiffness", _sized(nonnegative, f"{where}.stiffness", self.stiffness))
        object.__setattr__(self, "damping", _sized(nonnegative, f"{where}.damping", self.damping))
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
        object.__setattr__(self, "torque", _sized(real, f"{where}.torque", self.torque))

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
        object.__setattr__(self, "damping", _sized(nonnegative, f"{where}.damping", self.damping))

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
        object.__setattr__(self, "stiffness", _sized(positive, f"{where}.stiffness", self.stiffness))
        object.__setattr__(self, "damping", _sized(nonnegative, f"{where}.damping", self.damping))
        object.__setattr__(self, "width", _sized(positive, f"{where}.width", self.width))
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

@dataclass(frozen=True)
class RigidLatch:
    """At lock-up the root's rotation relative to the hub is constrained; a perfectly plastic impact
    (the velocities jump to the mass-orthogonal projection onto the locked constraints); the
    boom's drives are switched off."""

    kind = "rigid"

    def check(self, where):
        pass


@dataclass(frozen=True)
class SpringLatch:
    """A torsional spring-damper, relaxed at the lock angle, engaged at lock-up without a jump;
    the drive is switched off."""

    stiffness: float
    damping: float = 0.0
    kind = "spring"

    def check(self, where):
        object.__setattr__(self, "stiffness", _sized(positive, f"{where}.stiffness", self.stiffness))
        object.__setattr__(self, "damping", _sized(nonnegative, f"{where}.damping", self.damping))


@dataclass(frozen=True)
class NoLatch:
    """Lock-up is recorded as an event; nothing engages and the drive stays on."""

    kind = "none"

    def check(self, where):
        pass


Latch = Union[RigidLatch, SpringLatch, NoLatch]
LATCHES = {c.kind: c for c in (RigidLatch, SpringLatch, NoLatch)}


# --- booms, end, scenario ---------------------------------------------------------------------

@dataclass(frozen=True)
class Boom:
    """One flexible boom (``n_el`` ANCF cable elements).

    length, EI (bending stiffness), mass_per_length, EA (axial stiffness; None: 1e5 EI / L^2, an
    axial strain ~1e-5 of the bending scale; stiff drives want more, see models.build.AXIAL_STRAIN),
    tip_mass and tip_inertia (a point mass and its rotary inertia on the tip), root (position in
    the hub frame), direction (of the boom at the start, hub frame), sense (+1 counter-clockwise,
    -1 clockwise), drive, lock_angle (theta at lock-up, relative to the hub, in [0, pi]; 0:
    clamped from the start; pi: it never locks, a boom folded back onto its hub is not a
    lock-up; ``free``; theta is followed continuously, and a lock-up is theta reaching the lock
    angle from below), latch, name."""

    length: float
    EI: float
    mass_per_length: float
    tip_mass: float = 0.0
    tip_inertia: float = 0.0
    EA: float | None = None
    root: tuple = (0.0, 0.0)
    direction: tuple = (0.0, 1.0)
    sense: int = -1
    drive: Union[Drive, tuple] = field(default_factory=NoDrive)
    lock_angle: float = math.pi / 2
    latch: Latch = field(default_factory=RigidLatch)
    n_el: int = 16
    name: str = ""

    def check(self, where="boom"):
        for name in ("length", "EI", "mass_per_length"):
            object.__setattr__(self, name, _sized(positive, f"{where}.{name}", getattr(self, name)))
        for name in ("tip_mass", "tip_inertia"):
            object.__setattr__(self, name, _sized(nonnegative, f"{where}.{name}", getattr(self, name)))
        if self.EA is not None:
            object.__setattr__(self, "EA", _sized(positive, f"{where}.EA", self.EA))
        object.__setattr__(self, "root", _vector(f"{where}.root", self.root))
        if math.hypot(*self.root) > ROOT_LIMIT * self.length:
            raise ParameterError(f"{where}.root must lie within {ROOT_LIMIT:g} lengths ({where}.length = "
                                 f"{self.length:g}) of the hub's reference point, got {self.root}")
        object.__setattr__(self, "direction", _vector(f"{where}.direction", self.direction, unit=True))
        if self.sense not in (1, -1) or isinstance(self.sense, bool):
            raise ParameterError(f"{where}.sense must be +1 (counter-clockwise) or -1 (clockwise), got {self.sense!r}")
        lock = real(f"{where}.lock_angle", self.lock_angle)
        if not 0.0 <= lock <= math.pi:   # theta starts at 0 and grows in the boom's sense
            raise ParameterError(f"{where}.lock_angle must be in [0, pi] (0: clamped from the start, pi: it "
                                 f"never locks), got {lock}")
        object.__setattr__(self, "lock_angle", lock)
        n = self.n_el
        if isinstance(n, bool) or not isinstance(n, numbers.Integral) or not 1 <= n <= N_EL_MAX:
            shown = f"an integer of {len(str(n))} digits" if isinstance(n, numbers.Integral) and n > N_EL_MAX else repr(n)
            raise ParameterError(f"{where}.n_el must be an integer >= 1 and <= {N_EL_MAX}, got {shown}")
        object.__setattr__(self, "n_el", int(self.n_el))   # numpy's integers too (a sweep over np.arange)
        if not isinstance(self.name, str):
            raise ParameterError(f"{where}.name must be a string, got {self.name!r}")
        if isinstance(self.drive, (list, tuple)):
            if not self.drive:
                raise ParameterError(f"{where}.drive must be a drive or a non-empty tuple of drives (none: NoDrive())")
            object.__setattr__(self, "drive", tuple(self.drive))
            parts = [(f"drive[{j}]", d, DRIVES) for j, d in enumerate(self.drive)]
        else:
            parts = [("drive", self.drive, DRIVES)]
        for part, value, kinds in parts + [("latch", self.latch, LATCHES)]:
            if type(value) not in kinds.values():
                raise ParameterError(f"{where}.{part} must be one of {', '.join(c.__name__ for c in kinds.values())}, "
                                     f"got {value!r}")
            value.check(f"{where}.{part}")

    @property
    def drives(self) -> tuple:
        """The root drives, whose torques add (one drive: a tuple of one)."""
        return self.drive if isinstance(self.drive, tuple) else (self.drive,)

    def drive_torque(self, theta, theta_dot, t, state=REST) -> float:
        """The sum of the drives' torques (theta sense)."""
        return sum(d.torque_at(theta, theta_dot, t, state, self.lock_angle) for d in self.drives)

    def drive_potential(self, theta):
        """The drives' potential energy at theta (an array for an array)."""
        return sum(d.potential(theta, self.lock_angle) for d in self.drives)

    @property
    def mass(self) -> float:
        return self.mass_per_length * self.length

    @property
    def clamped(self) -> bool:
        """Locked from the start (lock angle 0)."""
        return self.lock_angle == 0.0

    @property
    def free(self) -> bool:
        """Never locks (lock angle pi): no lock-up is looked for."""
        return self.lock_angle == math.pi

    @property
    def clamped_frequency(self) -> float:
        """First natural frequency of the boom clamped at its root (rad per time unit): Rayleigh's
        estimate with the static tip-load shape, omega^2 = 3 EI / (L^3 (tip_mass + 33/140 m L)),
        exact without beam mass and 1.5 % high without a tip mass (3.568 against the exact
        3.516 sqrt(EI / (m L^4))); the tip inertia is left out."""
        return math.sqrt(3.0 * self.EI / (self.length**3 * (self.tip_mass + 33.0 / 140.0 * self.mass)))


EVENTS = (None, "first-locked", "all-locked")


@dataclass(frozen=True)
class End:
    """When the run stops: at ``time``, or ``after`` this long after ``event`` ("first-locked" or
    "all-locked") if that comes first (then ``time`` only bounds the wait for the event)."""

    time: float
    event: str | None = None
    after: float = 0.0

    def check(self, where="end"):
        object.__setattr__(self, "time", _sized(positive, f"{where}.time", self.time))
        if self.event not in EVENTS:
            raise ParameterError(f"{where}.event must be one of {EVENTS[1:]} or absent, got {self.event!r}")
        object.__setattr__(self, "after", _sized(nonnegative, f"{where}.after", self.after))

    @property
    def horizon(self) -> float:
        """The latest time a run can reach: ``time``, + ``after`` with an event (which may come at
        ``time``)."""
        return self.time + (self.after if self.event else 0.0)


@dataclass(frozen=True)
class Scales:
    """Units of the nondimensional outputs: time (e.g. 1/omega_p), length (L), moment (EI/L);
    the others follow (``unit``: energy as moment, momenta, force, rate; case.unit), as in
    SIBoom (whose ``scales`` are the memo's)."""

    time: float = 1.0
    length: float = 1.0
    moment: float = 1.0

    def check(self, where="scales"):
        for f in fields(self):
            object.__setattr__(self, f.name, _sized(positive, f"{where}.{f.name}", getattr(self, f.name)))

    def unit(self, kind: str | None) -> float:
        """One nondimensional unit of ``kind`` (None: an angle, 1) in the scenario's units."""
        return 1.0 if kind is None else unit(kind, self.time, self.length, self.moment)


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
            object.__setattr__(self, "dt", _sized(positive, f"{where}.dt", self.dt))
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
            if not isinstance(self.hub, (FixedHub, FreeHub)):
                raise ParameterError(f"solver.method = 'verlet' solves no constraints: the hub must be fixed or free, "
                                     f"got {type(self.hub).__name__}")
            for i, b in enumerate(booms):
                if isinstance(b.latch, RigidLatch):
                    raise ParameterError(f"boom[{i}].latch: solver.method = 'verlet' solves no constraints, so "
                                         "a rigid latch cannot engage: use a SpringLatch or NoLatch")
        if self.dt >= self.end.time:
            raise ParameterError(f"solver.dt must be < end.time = {self.end.time:g}, got {self.dt:g}")
        if self.end.event is not None and all(b.clamped or b.free for b in booms):
            raise ParameterError(f"end.event = {self.end.event!r} waits for a lock-up, and no boom can lock (each is "
                                 "clamped, lock angle 0, or free, lock angle pi): leave the event out")


# --- TOML -------------------------------------------------------------------------------------

def _table(cls, d, where, kinds=None):
    """A dataclass from a TOML table: unknown keys are refused by name, missing ones named."""
    if not isinstance(d, dict):
        raise ParameterError(f"{where} must be a table ([{where}] or {{ kind = ... }}), got {d!r}")
    d = dict(d)
    if kinds is not None:
        kind = d.pop("kind", None)
        if kind not in kinds:
            raise ParameterError(f"{where}.kind must be one of {sorted(kinds)}, got {kind!r}")
        cls = kinds[kind]
    names = {f.name for f in fields(cls)}
    unknown = set(d) - names
    if unknown:
        raise ParameterError(f"{where}: unknown key(s) {sorted(unknown)} (known: {sorted(names)})")
    missing = [f.name for f in fields(cls) if f.name not in d and f.default is MISSING and f.default_factory is MISSING]
    if missing:
        raise ParameterError(f"{where}{'' if kinds is None else f' ({cls.kind})'} needs {', '.join(missing)}")
    return cls(**d)


def from_dict(d: dict) -> Scenario:
    """A Scenario from the dictionary of a TOML file (``[hub]``, ``[[boom]]``, ``[end]``, ``[scales]``,
    ``[solver]``)."""
    unknown = set(d) - {"name", "hub", "boom", "end", "scales", "solver"}
    if unknown:
        raise ParameterError(f"unknown top-level key(s) {sorted(unknown)} (known: name, hub, boom, end, scales, solver)")
    for key in ("hub", "boom", "end"):
        if key not in d:
            raise ParameterError(f"the scenario needs [{key}]" if key != "boom" else "the scenario needs [[boom]] tables")
    booms = []
    for i, b in enumerate(d["boom"] if isinstance(d["boom"], list) else [d["boom"]]):
        if not isinstance(b, dict):
            raise ParameterError(f"boom[{i}] must be a [[boom]] table, got {b!r}")
        b = dict(b)
        if isinstance(b.get("drive"), list):   # drives in parallel: [[boom.drive]] tables
            b["drive"] = tuple(_table(None, x, f"boom[{i}].drive[{j}]", DRIVES) for j, x in enumerate(b["drive"]))
        elif "drive" in b:
            b["drive"] = _table(None, b["drive"], f"boom[{i}].drive", DRIVES)
        if "latch" in b:
            b["latch"] = _table(None, b["latch"], f"boom[{i}].latch", LATCHES)
        booms.append(_table(Boom, b, f"boom[{i}]"))
    return Scenario(hub=_table(None, d["hub"], "hub", HUBS), booms=tuple(booms), end=_table(End, d["end"], "end"),
                    scales=_table(Scales, d.get("scales", {}), "scales"),
                    solver=_table(Solver, d.get("solver", {}), "solver"), name=d.get("name", ""))


def loads(text: str, source: str | None = None) -> Scenario:
    """The scenario of TOML ``text``; ``source``: where it came from, named in every error."""
    where = f"{source}: " if source else ""
    try:
        return from_dict(tomllib.loads(text))
    except tomllib.TOMLDecodeError as err:
        raise ParameterError(f"{where}not a TOML file: {err}") from None
    except RecursionError:   # tomllib parses arrays and inline tables recursively
        raise ParameterError(f"{where}not a scenario file: its arrays or inline tables are nested too deeply "
                             f"for the TOML reader") from None
    except ParameterError as err:
        raise ParameterError(f"{where}{err}") from None


SCENARIO_FILE_LIMIT = 2**24
"""bytes: the largest scenario file read (16 MiB; the examples are ~1 kB): /dev/zero or a wrong
file is refused instead of read until memory runs out."""


def read(path) -> Scenario:
    """The scenario of TOML file ``path``; a ParameterError naming it for anything that is not one."""
    try:    # O_NONBLOCK: a FIFO opens at once (and is refused by fstat), instead of waiting for a writer
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    except OSError as err:
        raise ParameterError(f"cannot read scenario file {path}: {err.strerror}") from None
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise ParameterError(f"{path}: not a scenario file: not a regular file (a FIFO, a device or a folder)")
    with open(fd, "rb") as f:
        try:
            data = f.read(SCENARIO_FILE_LIMIT + 1)
        except OSError as err:
            raise ParameterError(f"cannot read scenario file {path}: {err.strerror}") from None
    if len(data) > SCENARIO_FILE_LIMIT:
        raise ParameterError(f"{path}: not a scenario file: longer than {SCENARIO_FILE_LIMIT >> 20} MiB")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:   # TOML is UTF-8 (a file saved as UTF-16, say)
        raise ParameterError(f"{path}: not a TOML file: not UTF-8 text ({err.reason} at byte {err.start})") from None
    return loads(text, source=str(path))


def to_dict(s: Scenario, name_functions: bool = False) -> dict:
    """The TOML dictionary of a scenario (expressions as their strings; a Python function has no
    TOML form: ParameterError, or with ``name_functions`` a record ``{"python_function": name}``
    that says what ran but cannot be read back)."""
    def table(obj, where):
        out = {"kind": obj.kind} if hasattr(type(obj), "kind") else {}
        for f in fields(obj):
            value = getattr(obj, f.name)
            if isinstance(value, Expression):
                if isinstance(value.source, str):
                    value = value.source
                elif name_functions:
                    value = {"python_function": getattr(value.source, "__qualname__", repr(value.source))}
                else:
                    raise ParameterError(f"{where}.{f.name} is a Python function: it has no TOML form "
                                         "(write it as an expression string)")
            elif hasattr(value, "check"):
                value = table(value, f"{where}.{f.name}")
            elif isinstance(value, tuple) and value and hasattr(value[0], "check"):
                value = [table(x, f"{where}.{f.name}[{j}]") for j, x in enumerate(value)]
            elif isinstance(value, tuple):
                value = list(value)
            if value is not None:
                out[f.name] = value
        return out

    return {"name": s.name, "hub": table(s.hub, "hub"), "end": table(s.end, "end"),
            "scales": table(s.scales, "scales"), "solver": table(s.solver, "solver"),
            "boom": [table(b, f"boom[{i}]") for i, b in enumerate(s.booms)]}


_TOML_ESCAPES = {"\\": "\\\\", '"': '\\"', "\n": "\\n", "\t": "\\t", "\r": "\\r"}


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)   # repr: round-trips exactly
    if isinstance(v, str):   # a TOML basic string: backslash, quote and every control character escaped
        return '"' + "".join(_TOML_ESCAPES.get(c) or (f"\\u{ord(c):04x}" if ord(c) < 0x20 or ord(c) == 0x7f else c)
                             for c in v) + '"'
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    raise ParameterError(f"no TOML form for {v!r}")


def dumps(s: Scenario) -> str:
    """TOML text of a scenario (tomllib reads it back to an equal scenario)."""
    d = to_dict(s)
    lines = [f"name = {_value(d['name'])}", ""]

    def emit(header, table):
        lines.append(header)
        subtables = []
        for k, v in table.items():
            if isinstance(v, dict) or (isinstance(v, list) and v and isinstance(v[0], dict)):
                subtables.append((k, v))
            else:
                lines.append(f"{k} = {_value(v)}")
        lines.append("")
        return subtables

    for key in ("hub", "end", "scales", "solver"):
        emit(f"[{key}]", d[key])
    for b in d["boom"]:
        for k, v in emit("[[boom]]", b):
            for x in v if isinstance(v, list) else [v]:
                emit(f"[[boom.{k}]]" if isinstance(v, list) else f"[boom.{k}]", x)
    return "\n".join(lines)


def write(s: Scenario, path) -> None:
    text = dumps(s)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
