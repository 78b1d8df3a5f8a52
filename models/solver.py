"""Exudyn's solver as the runs use it: the tuned settings (fixed steps, generalized-alpha or
velocity Verlet, Newton tolerances scaled to the residual's round-off), the solve with Ctrl-C
deferred and a drive law's own error raised by name, the post-step watch of a run (wall clock,
Ctrl-C, the user's on_step), and the system's linearisation and mass matrix.
"""
from __future__ import annotations

import math
import signal
import threading
import time
from contextlib import contextmanager

import exudyn as exu
import numpy as np
from scipy.sparse import csc_matrix

from .. import scenario as S
from ..case import ParameterError
from ..result import Failure, RunFailure

from . import assembly as A

_NEWTON_RTOL = 1e-6     # Newton relative tolerance: 1e-8 (Exudyn's default) costs up to 2.5x the time
                        # and moves tau_D, w_lock by < 2e-7, 1000x below the discretisation error
                        # (tests/test_models.py::test_newton_tolerance_is_converged)
_NEWTON_ATOL = 1e-10    # Newton absolute tolerance (Exudyn default), raised to the round-off floor
_FLOOR_FACTOR = 10.0    # absolute tolerance / estimated round-off floor of the residual
_MAX_HALVINGS = 6       # fallback step halvings of a step whose Newton diverges


def residual_floor(sc: S.Scenario) -> float:
    """Round-off floor of Exudyn's Newton residual (2-norm of the ODE2 forces), scaled units.

    The axial terms of the cable residual are EA/h times coordinates of size L, so their
    rounding error is ~ eps EA/h L per coordinate, ~ eps EA/h L sqrt(n) in the 2-norm
    (n coordinates; the stiffest boom counts).  With EA = 1e5 EI/L^2 and n_el = 64 that is ~2e-8
    (measured stagnation: ~5e-9), far above Exudyn's absolute tolerance 1e-10, while the driving
    spring torque is k pi/2 (0.016 for k = 0.01), so 1e-8 of it is below the floor too: Newton
    stagnates and fails after 25 iterations.  This floor is the scale for the absolute tolerance.
    """
    n = sum(4 * (b.n_el + 1) for b in sc.booms)
    return float(max(np.finfo(float).eps * A.axial_stiffness(b) / (b.length / b.n_el) * b.length * math.sqrt(n)
                     for b in sc.booms))


def force_scale(sc: S.Scenario) -> float:
    """The force unit of the Newton residual, max EI / L^2 over the booms (1 in the memo's units,
    where _NEWTON_ATOL is Exudyn's default): the absolute tolerance scales with it, so that a
    scenario in other units converges as far.  A fixed 1e-10 let Newton stop at once on a boom of
    EI = mass_per_length = 1e-12 under a torque of 1e-13 (its residual starts below it): the run
    'locked' at t = 0.46, the same boom in units 1e12 larger does not lock by t = 0.5."""
    return max(b.EI / b.length**2 for b in sc.booms)


def settings(dtau: float, tau0: float, tau1: float, spectral_radius: float, *,
             scenario: S.Scenario | None = None, from_rest: bool = False) -> exu.SimulationSettings:
    """Generalized-alpha settings with fixed steps, no files, sensors recorded at every step
    (velocity Verlet's instead where the scenario's solver says so, scenario.Solver).

    scenario: scales the Newton absolute tolerance to its force unit (``force_scale``) and keeps it
    above the residual's round-off floor (see ``residual_floor``); from_rest: the start of
    deployment, where the initial accelerations are not computed (a_0 = 0, see docs/models.md):
    the preload torque k pi/2, applied suddenly to the root slope coordinates, gives them
    accelerations growing like n_el^3 (slope coordinates carry mass ~ rho h^3), and
    generalized-alpha's predictor puts h^2 a_0 into the first guess, far outside Newton's
    convergence region on fine meshes.
    """
    ss = exu.SimulationSettings()
    ss.solution.file.write = False
    ss.solution.sensors.writeHeader = False
    ss.solution.sensors.writePeriod = 0.5 * dtau   # every step (the sensors are in memory)
    ti = ss.timeIntegration
    ti.startTime, ti.endTime = tau0, tau1
    ti.numberOfSteps = max(1, int(math.ceil((tau1 - tau0) / dtau - 1e-9)))
    ti.verboseMode = 0
    ti.stepInformation = 0
    ti.generalizedAlpha.spectralRadius = spectral_radius
    ti.generalizedAlpha.computeInitialAccelerations = not from_rest
    if scenario is not None and scenario.solver.explicit:   # velocity Verlet: fixed steps, no Newton
        ti.solverType = exu.DynamicSolverType.VelocityVerlet
        ti.adaptiveStep = False
        ti.explicit.computeEndOfStepAccelerations = True   # the sensors' accelerations belong to the step's end
        return ss
    ti.newton.relativeTolerance = _NEWTON_RTOL
    ti.newton.absoluteTolerance = _NEWTON_ATOL if scenario is None else \
        max(_NEWTON_ATOL * force_scale(scenario), _FLOOR_FACTOR * residual_floor(scenario))
    # Fixed steps dtau.  Only where Newton truly diverges (e.g. the first step at k = 100, zeta = 0,
    # n_el = 64, dtau = 2e-3: the root element turns too far in one step) Exudyn halves that step,
    # at most _MAX_HALVINGS times, then fails; the runs count such steps (info["reduced_steps"]).
    ti.adaptiveStep = True
    ti.minimumStepSize = dtau / 2**_MAX_HALVINGS
    ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    ss.linearSolver.reuseAnalyzedPattern = True   # one sparsity pattern per run: analyse once
    return ss


class Sigint:
    """Ctrl-C during Exudyn's solves and linearisations, counted instead of raised.

    Exudyn catches every exception raised in a Python user function (the post-step function, a
    spring law) and turns it into a failed solve or a ModelError with its traceback: a
    KeyboardInterrupt would become a FAILED result, or exit 1 with Exudyn's dump.  So, while
    ``deferred()`` is active and Python's own SIGINT handler is in place (the main thread), the
    first Ctrl-C only counts and marks the interrupt pending for the laws (scenario.interrupt);
    the post-step function (StepWatch) stops the solve at the end of the step, and a law being
    evaluated (a slow one, sleeping, say) or called later raises KeyboardInterrupt at once, which
    ends Exudyn's call; ``call`` raises KeyboardInterrupt once Exudyn returns.  A second Ctrl-C
    raises at once.  Elsewhere (a pool worker that ignores SIGINT, a thread, a custom handler)
    the handler is left alone."""

    def __init__(self):
        self.count = 0

    @contextmanager
    def deferred(self):
        if threading.current_thread() is not threading.main_thread() or \
                signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
            yield
            return

        def handler(signum, frame):
            self.count += 1
            S.interrupt(True)
            if self.count > 1 or S.evaluating():
                raise KeyboardInterrupt

        previous = signal.signal(signal.SIGINT, handler)
        try:
            yield
        finally:
            signal.signal(signal.SIGINT, previous)
            S.interrupt(False)

    def call(self, model: A.Model, f, *args, **kwargs):
        """Exudyn's ``f(*args, **kwargs)`` (a solve, a linearisation) with Ctrl-C deferred: its
        result, or KeyboardInterrupt once it returns or raises after a Ctrl-C, or the error of a
        law that failed inside it (ParameterError naming the law) instead of Exudyn's wrapped one."""
        with self.deferred():
            try:
                out = f(*args, **kwargs)
            except Exception:
                if self.count:
                    raise KeyboardInterrupt from None
                if model.law_error() is not None:
                    raise model.law_error() from None
                raise
        if self.count:
            raise KeyboardInterrupt
        return out


@contextmanager
def _console(on: bool):
    """Exudyn's console output on or off while a solve runs: its velocity Verlet prints "still
    under development" at every solve (the redone steps of a lock-up location are ~40 solves);
    failures reach the caller through the solver's error string, not the console."""
    before = exu.config.printToConsole
    exu.config.printToConsole = before and on
    try:
        yield
    finally:
        exu.config.printToConsole = before


def time_word(model: A.Model) -> str:
    """The name of the model's time in messages: the memo's tau for its case, else t (the
    scenario's own time unit)."""
    return "tau" if model.spec is not None else "t"


def solve(model: A.Model, ss, sigint: Sigint | None = None) -> None:
    """Run Exudyn's solver (implicit, or explicit as ``settings`` chose); RunFailure(SOLVER) when it breaks down, KeyboardInterrupt
    after it when Ctrl-C came during it (``sigint``: the count a post-step function reads)."""
    sigint = Sigint() if sigint is None else sigint
    explicit = ss.timeIntegration.solverType == exu.DynamicSolverType.VelocityVerlet
    solver = exu.MainSolverExplicit() if explicit else exu.MainSolverImplicitSecondOrder()
    with _console(not explicit):
        try:
            ok = sigint.call(model, solver.SolveSystem, model.mbs, ss)
        except ParameterError:     # a law's own error, named (Sigint.call)
            raise
        except Exception as err:   # Exudyn raises on singular Jacobians and similar
            raise RunFailure(Failure.SOLVER, f"Exudyn solver raised: {err}".strip()) from None
    if model.law_error() is not None:   # a drive law that failed inside Exudyn: bad input, named
        raise model.law_error()
    if not ok:
        raise RunFailure(Failure.SOLVER, f"Exudyn solver failed at {time_word(model)} = "
                                         f"{model.mbs.systemData.GetTime():.6g}: {solver.GetErrorString()}".strip())


def user_step(on_step, mbs, t, time_word="t") -> bool:
    """The user's post-step function ``on_step(mbs, t)``: False ends the run, anything else goes
    on; one that raises is bad input (S.LawFailure naming it and t), not a solver failure."""
    try:
        return on_step(mbs, t) is not False
    except Exception as err:
        raise S.LawFailure(f"on_step failed at {time_word} = {t:.6g}: {type(err).__name__}: {err}") from None


class StepWatch:
    """Post-step function: counts steps shorter than dtau (Exudyn's fallback halving), stops the
    run at a wall-clock deadline, on Ctrl-C (``Sigint``), or when ``go_on(q)`` is False (q: ODE2
    coordinates); then calls the user's ``on_step(mbs, t)`` (an Exudyn post-step function) for
    the steps the run keeps, and stops when it returns False (``user_stop``).  Exudyn calls the
    post-step function once at the start of a solve too; ``restart``: that call is a stage's
    restart after a latch, which the user's function does not see again."""

    def __init__(self, model, dtau, tau1, deadline, go_on=None, on_step=None, restart=False):
        self.sd, self.dtau, self.tau1, self.deadline, self.go_on, self.on_step = \
            model.mbs.systemData, dtau, tau1, deadline, go_on, on_step
        self.restart, self.time_word = restart, time_word(model)
        self.t_last, self.reduced, self.timeout, self.user_stop, self.user_error = None, 0, False, False, None
        self.sigint, self.start = Sigint(), time.perf_counter()

    def __call__(self, mbs, t):
        if self.t_last is not None and t - self.t_last < (1 - 1e-9) * self.dtau \
                and t < self.tau1 - 1e-9 * self.dtau:
            self.reduced += 1
        start, self.t_last = self.t_last is None, t
        if self.sigint.count:
            return False
        if time.perf_counter() > self.deadline:
            self.timeout = True
            return False
        if self.go_on is not None and not self.go_on(self.sd.GetODE2Coordinates()):
            return False      # a crossing (that step is redone) or a blow-up: not a kept step
        if self.on_step is not None and not (start and self.restart):
            try:
                go = user_step(self.on_step, mbs, t, self.time_word)
            except S.LawFailure as err:   # raised by solve once Exudyn returns (it would wrap it)
                self.user_error = err
                return False
            if not go:
                self.user_stop = True
                return False
        return True

    def solve(self, model, ss) -> None:
        ti = ss.timeIntegration       # the fixed step is the interval over the step count, <= dtau
        self.dtau = (ti.endTime - ti.startTime) / ti.numberOfSteps
        model.mbs.SetPostStepUserFunction(self)
        try:
            solve(model, ss, self.sigint)
        finally:
            model.mbs.SetPostStepUserFunction(0)
        if self.user_error is not None:
            raise self.user_error

    def stopped_at(self) -> str:
        """Where a wall-clock stop happened: the last step's time (``time_word``; from the post-step
        function, not Exudyn's system time) and the seconds spent."""
        return (f"wall-clock limit reached at {self.time_word} = {self.t_last:.6g} (step {self.dtau:.3g}) after "
                f"{time.perf_counter() - self.start:.0f} s")


def linearized(model: A.Model, settings_, **options):
    """Exudyn's ComputeLinearizedSystem of the model (M, K, D, ...), which evaluates the drive
    laws: a law that fails there (at t = 0 before the first step, say) is the ParameterError it
    raised, and Ctrl-C a KeyboardInterrupt, not Exudyn's wrapped error with its traceback
    (``Sigint.call``)."""
    return Sigint().call(model, model.mbs.ComputeLinearizedSystem, settings_, **options)


def mass_matrix(model: A.Model) -> csc_matrix:
    """The system's mass matrix, sparse: constant for these elements (cables, point masses, rigid
    hub), a few nonzeros per row.  Sparse products and LU instead of dense ones: a dense 275 x 275
    solve took 1-2 ms on one thread but 0.2-0.5 s under multithreaded BLAS on a loaded 2-core machine
    (measured; bench/bench_scenarios.py), and V M over all samples is 30x fewer operations."""
    return csc_matrix(np.asarray(linearized(model, settings(1.0, 0.0, 1.0, 0.8))[0]))


VERLET_SAFETY = 1.0
"""dt omega_max at most this with velocity Verlet, half its linear stability limit 2: omega_max is
linearised at the start state, and the moving booms stiffen.  Measured on the unequal booms of
tests/test_scenario.py on a free hub (omega_max = 1.06e4 at rest): the run blew up at
dt omega_max = 2.13 and ran at 1.91."""


def verlet_dt_limit(model: A.Model) -> float:
    """The largest step velocity Verlet may take on ``model`` (VERLET_SAFETY / omega_max, the top
    frequency of the system linearised at its current state)."""
    M, K = (np.asarray(x) for x in linearized(model, settings(1.0, 0.0, 1.0, 0.8))[:2])
    omega2 = np.abs(np.linalg.eigvals(np.linalg.solve(M, K)))
    return VERLET_SAFETY / math.sqrt(float(omega2.max()))


def check_verlet_step(model: A.Model, dt: float) -> None:
    limit = verlet_dt_limit(model)
    if dt > limit:
        raise ParameterError(f"solver.dt = {dt:.3g} is above velocity Verlet's stable step {limit:.3g} for this "
                             f"scenario ({VERLET_SAFETY:g} / its highest frequency): use a smaller solver.dt")
