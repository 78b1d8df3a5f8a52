"""Law expressions and their time limit: the formulas a scenario file holds (a drive's law, a
prescribed hub's motion), checked against a whitelist of syntax when read, evaluated in floating
point, each evaluation timed (``law_time_limit``) and interruptible by Ctrl-C (``interrupt``)."""
from __future__ import annotations

import ast
import math
import signal
import sys
import threading
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Callable, Union

from ..checks import ParameterError
from ..units import MAGNITUDE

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
