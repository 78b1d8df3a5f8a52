"""Deployment, lock-up location, latch and post-lock-up vibration of a built Model.

``simulate(model, ...)`` runs one discretisation of a Model from the builder
(``build_model(spec(case, ...))``), so a user can change the scenario first; ``accuracy.deploy``
is the public entry point, with error bars from a second discretisation.

Lock-up (memo: "when the boom root has deployed through a 90 degree angle the root joint is
assumed to lock-up and become perfectly rigid"): the integration stops after the first step whose
end has theta >= pi/2; that step is then redone from its start state with the step size that
lands on theta = pi/2 (Brent's method on the step size, to ~1e-13 in tau).  The redone step is
a restart of the integrator (accelerations recomputed from the equations of motion), because
Exudyn gives no way to set the generalized-alpha algorithmic accelerations back.
"""
from __future__ import annotations

import math
import signal
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass, replace

import exudyn as exu
import numpy as np
from scipy.linalg import eigh
from scipy.optimize import brentq
from scipy.sparse import csc_matrix
from scipy.sparse.linalg import splu

from .. import scenario as S
from ..case import Case, ParameterError, check_tau_max, positive, real
from ..cost import POINT_BUDGET, rayleigh_frequency
from ..result import (Deployment, Failure, Histories, LockUp, PostLock, RunFailure, Status, check_lock_rate,
                               check_periods, fragile_passage)

from . import assembly as A
from . import build as B
from . import geometry as G

_BLOW_UP = 1e3          # |coordinate| / L beyond which the motion has blown up
_LOCK_RESOLUTION = 1e-6 # theta' at a crossing below which Newton's tolerance decides its time
_NEWTON_RTOL = 1e-6     # Newton relative tolerance: 1e-8 (Exudyn's default) costs up to 2.5x the time
                        # and moves tau_D, w_lock by < 2e-7, 1000x below the discretisation error
                        # (tests/test_models.py::test_newton_tolerance_is_converged)
_NEWTON_ATOL = 1e-10    # Newton absolute tolerance (Exudyn default), raised to the round-off floor
_FLOOR_FACTOR = 10.0    # absolute tolerance / estimated round-off floor of the residual
WALL_LIMIT = 600.0      # s: default wall-clock guard of one deployment run
_MAX_HALVINGS = 6       # fallback step halvings of a step whose Newton diverges
SECONDS_PER_ELEMENT_STEP = 5e-6   # CPU s an element-step costs (bench/bench_models.py, table 2: us/step/n_el)
COST_LIMIT = POINT_BUDGET / SECONDS_PER_ELEMENT_STEP
                        # 5e7 element-steps beyond which a run needs allow_expensive: 300x the default
                        # run's bound (n_el = 16, dtau = 1e-3, tau_max = 10)
MAX_STEPS = 2**31 - 1   # Exudyn counts steps in a 32-bit int: more wrap round to nonsense times
DENSE_LIMIT = 2.0**31   # bytes of Exudyn's dense M, K, D beyond which a run needs allow_expensive:
                        # ~9500 coordinates (2300 elements; the default run has 68)


def check_budget(steps: int, cost: float, coordinates: int, allow_expensive, *, step: str, run: str) -> None:
    """Refuse, before anything is built, a run of ``steps`` steps Exudyn cannot count (more than
    MAX_STEPS in one solve) or, unless ``allow_expensive`` (a bool), one of ``cost``
    element-steps beyond COST_LIMIT or of so many ODE2 ``coordinates`` that the dense matrices of
    Exudyn's linearisation (mass matrix, start accelerations, latch: M, K, D, 24 bytes each per
    coordinate squared) pass DENSE_LIMIT (n_el 20000 crashed Exudyn with a segmentation fault).
    step: the step size that makes the steps ("dtau = 1e-09"); run: what is run."""
    if not isinstance(allow_expensive, (bool, np.bool_)):
        raise ParameterError(f"allow_expensive must be True or False, got {allow_expensive!r}")
    if steps > MAX_STEPS:
        raise ParameterError(f"{step} makes {steps:.3g} steps, more than Exudyn's step counter holds "
                             f"({MAX_STEPS}): raise it")
    if allow_expensive:
        return
    dense = 24.0 * coordinates**2
    if cost > COST_LIMIT:
        raise ParameterError(f"{run}: an estimated {cost:.3g} element-steps, {cost / COST_LIMIT:.3g}x the "
                             f"{COST_LIMIT:.0e} allowed without allow_expensive=True (CLI: --allow-expensive); at "
                             f"~5 us each, {SECONDS_PER_ELEMENT_STEP * cost / 60:.0f} min")
    if dense > DENSE_LIMIT:
        raise ParameterError(f"{run}: {coordinates} coordinates make Exudyn's dense linearisation "
                             f"{dense / 2**30:.3g} GiB, more than the {DENSE_LIMIT / 2**30:.0f} GiB allowed without "
                             f"allow_expensive=True (CLI: --allow-expensive): fewer elements")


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


def _solve(model: B.Model, ss, sigint: Sigint | None = None) -> None:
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
            _solve(model, ss, self.sigint)
        finally:
            model.mbs.SetPostStepUserFunction(0)
        if self.user_error is not None:
            raise self.user_error

    def stopped_at(self) -> str:
        """Where a wall-clock stop happened: the last step's time (``time_word``; from the post-step
        function, not Exudyn's system time) and the seconds spent."""
        return (f"wall-clock limit reached at {self.time_word} = {self.t_last:.6g} (step {self.dtau:.3g}) after "
                f"{time.perf_counter() - self.start:.0f} s")


SIMULTANEOUS = 1e-9
"""rad: booms this close to their lock angle when the first one locks latch at the same instant
(the two booms of the symmetric full model reach pi/2 together to round-off)."""


@dataclass(frozen=True, eq=False)
class Stage:
    """The sensor records of one stage of a run (between lock-ups): ``data[name]`` rows are
    (t, values...), ``locked`` the booms locked during it."""

    t0: float
    t1: float
    locked: frozenset
    data: dict


@dataclass(frozen=True, eq=False)
class Run:
    """What a staged run recorded: its stages, the lock-ups in order, why it ended, and counts."""

    stages: tuple
    lockups: tuple
    ended: str            # "end-time", "event", "no-lockup" or "stopped" (by on_step)
    info: dict


def _read_sensors(model: A.Model) -> dict:
    """Every sensor's record of the last solve (Exudyn keeps only that one)."""
    get = model.mbs.GetSensorStoredData
    data = {f"hub.{n}": np.array(get(s)) for n, s in model.hub_sensors.items()}
    for b in model.booms:
        data.update({f"{b.index}.{n}": np.array(get(s)) for n, s in b.sensors.items()})
    return data


def _drop_last(data: dict) -> dict:
    return {k: v[:-1] for k, v in data.items()}


def _state(model, configuration):
    q, v = model.coordinates(configuration)
    return np.array(q), np.array(v)


class RootAngles:
    """The booms' root angles theta relative to the hub, followed continuously through the run.
    assembly.root_angle is atan2's, in (-pi, pi]; the boom is not bound to that interval: each
    angle read is taken as the one of its 2 pi class nearest to the boom's last kept angle
    (``last``, from the start state on), as numpy.unwrap does along a history.  So a lock-up is
    theta reaching lock_angle from below: a boom turned backwards past -pi does not latch where
    atan2 wraps, and a lock angle near pi is caught however the step straddles pi.  Where theta
    never wraps (the memo's runs) the angle is atan2's, bit for bit."""

    def __init__(self, model: A.Model, q, v):
        self.last = {b.index: model.root_angle(b, q, v)[0] for b in model.booms}

    def at(self, b, theta: float) -> float:
        """Boom b's continuous angle for the wrapped reading theta."""
        ref = self.last[b.index]
        return theta + 2 * math.pi * round((ref - theta) / (2 * math.pi))

    def gap(self, model: A.Model, booms, q, v) -> float:
        """max over ``booms`` of theta - lock_angle: >= 0 once one of them has reached its lock."""
        return max(self.at(b, model.root_angle(b, q, v)[0]) - b.boom.lock_angle for b in booms)

    def keep(self, model: A.Model, booms, q, v) -> None:
        """The angles of ``booms`` at the state (q, v) that the run keeps."""
        for b in booms:
            self.last[b.index] = self.at(b, model.root_angle(b, q, v)[0])


def _crossing_test(model: A.Model, booms, angles: RootAngles):
    """A cheap once-per-step test on the coordinates q alone: has any of ``booms`` reached its
    lock angle relative to the hub (``RootAngles.gap`` >= 0, the same angle as
    assembly.root_angle)?  A step that has not is kept in ``angles``; one that has is redone
    from its start (``locate``), whose angles stay the last kept."""
    if not booms:
        return lambda q: False
    hub = None if model.hub_node is None else int(model.node_indices(model.hub_node)[2])
    rows = [(int(model.node_indices(b.nodes[0])[2]), int(model.node_indices(b.nodes[0])[3]), b.refs[0][2],
             b.refs[0][3], b) for b in booms]

    def crossed(q):
        now = []
        for ix, iy, rx, ry, b in rows:
            d = b.direction if hub is None else G.turned(b.direction, q[hub])
            theta = angles.at(b, G.root_angle((rx + q[ix], ry + q[iy]), d, b.sense))
            if theta >= b.boom.lock_angle:
                return True
            now.append(theta)
        angles.last.update((b.index, theta) for (*_, b), theta in zip(rows, now))
        return False

    return crossed


def _step(model: A.Model, booms, angles, q, v, tau0, h, spectral_radius):
    """One restarted step of size h from state (q, v) at tau0: (gap, q1, v1)."""
    model.set_initial(q, v)
    model.mbs.SetPostStepUserFunction(0)
    _solve(model, settings(h, tau0, tau0 + h, spectral_radius, scenario=model.scenario))
    q1, v1 = _state(model, exu.ConfigurationType.Current)
    return angles.gap(model, booms, q1, v1), q1, v1


def locate(model: A.Model, angles: RootAngles, q, v, tau0, dtau, spectral_radius, booms=None):
    """The step size h* in (0, 2 dtau] where the first of ``booms`` (default: all) reaches its
    lock angle (``angles``: the run's, kept at the step's start), and the state there: Brent on
    the step size of the redone step.

    The gap < 0 at tau0 and >= 0 at tau0 + dtau on the main run; the restarted step may differ
    slightly, hence the bracket is widened to 2 dtau if needed.  Returns (h*, q*, v*)."""
    booms = model.booms if booms is None else booms
    hi = dtau
    for _ in range(2):
        if _step(model, booms, angles, q, v, tau0, hi, spectral_radius)[0] >= 0:
            break
        hi *= 2
    else:
        raise RunFailure(Failure.LOCKUP_LOST, "lock-up crossing lost when the last step was redone")
    gap0 = angles.gap(model, booms, q, v)   # the gap at h = 0 is the start state's: no solve.  A solve of
    if gap0 >= 0:                     # a step of 1e-9 dtau is ill-conditioned (1/h^2 in the iteration
        return 0.0, q, v              # matrix) and failed Newton on four booms on a free hub, dt 5e-4

    def gap(h):
        return gap0 if h == 0.0 else _step(model, booms, angles, q, v, tau0, h, spectral_radius)[0]
    try:
        h_star = brentq(gap, 0.0, hi, xtol=1e-13, rtol=4 * np.finfo(float).eps, maxiter=60)
    except RuntimeError:
        raise RunFailure(Failure.LOCKUP_LOST, "Brent iteration on the lock-up step did not converge") from None
    _, q1, v1 = _step(model, booms, angles, q, v, tau0, h_star, spectral_radius)
    return h_star, q1, v1


def latch(model: A.Model, q, v, settings_, booms=None):
    """Lock ``booms`` (default: all) at state (q, v); returns (v after the latch, kinetic energy lost).

    Rigid latch, perfectly plastic: v+ = v - M^-1 G^T (G M^-1 G^T)^-1 G v with G the Jacobian of
    all constraints once locked, i.e. the impulse acts only through the constraints (G^T lambda),
    so the momentum u^T M v of every motion u the locked system allows (G u = 0) is unchanged and
    G v+ = 0.  A compliant latch engages without a jump; so does NoLatch (nothing engages).
    """
    booms = model.booms if booms is None else booms
    model.set_initial(q, v)
    for b in booms:
        model.set_locked(b, True)
    if not any(isinstance(b.boom.latch, S.RigidLatch) for b in booms):
        return v, 0.0
    Ct = linearized(model, settings_, returnConstraintJacobian=True)[3]
    G = np.asarray(Ct).T
    G = G[np.abs(G).sum(axis=1) > 0]          # JointGeneric keeps rows for its free axes
    M = mass_matrix(model)
    MiGt = splu(M).solve(np.ascontiguousarray(G.T))
    v_plus = v - MiGt @ np.linalg.solve(G @ MiGt, G @ v)
    dv = v - v_plus
    return v_plus, 0.5 * float(dv @ (M @ dv))


def locked_frequency(s: B.Spec) -> float:
    """First natural frequency (per tau) of the locked half model, straight along +x at rest.

    A property of the locked structure alone (the same for the half and the full model), used as
    the unit of the post-lock-up window.  The rigid-body mode of a free hub (the half model's hub
    translates along y) is left out by count, not by a threshold: its computed frequency is
    round-off, sqrt(eps |K|/|M|), which grows with the mesh and the axial stiffness and passed a
    threshold of 1e-3 of the beam scale at n_el = 64 (0.004 at k = 0.1, m_R = 1, where the first
    mode is 8.13), which made the window 2000x too long.
    """
    twin = B.build_model(replace(s, full=False, spring_law=None, latch=B.Latch()))
    q = np.zeros(twin.mbs.systemData.ODE2Size())
    h = s.units.L / s.n_el
    for i, node in enumerate(twin.boom.nodes):   # displacements from the reference along +y
        q[twin.node_indices(node)] = [i * h, -i * h, 1.0, -1.0]
    twin.set_initial(q, np.zeros_like(q))
    twin.set_deployed(locked=True)
    ss = settings(1.0, 0.0, 1.0, 0.8)
    M, K = twin.mbs.ComputeLinearizedSystem(ss, projectIntoConstraintNullspace=True)[:2]
    omega = np.sqrt(np.abs(eigh(0.5 * (K + K.T), 0.5 * (M + M.T), eigvals_only=True)))
    rigid_modes = 0 if math.isinf(s.units.m_hub) else 1
    return float(np.sort(omega)[rigid_modes])


def _rigid_modes(model: A.Model) -> list:
    """Motions of the whole system as one rigid body that the hub allows, at the start state
    (hub at the origin): x and y translations and the rotation about the hub's reference point
    for a free hub, the translation along the guide for a guided hub, none for a fixed or
    prescribed one."""
    hub = model.scenario.hub
    n = model.mbs.systemData.ODE2Size()
    if isinstance(hub, (S.FixedHub, S.PrescribedHub)):
        return []
    ux, uy, ur = np.zeros(n), np.zeros(n), np.zeros(n)
    i = model.node_indices(model.hub_node)
    ux[i[0]], uy[i[1]], ur[i[2]] = 1.0, 1.0, 1.0
    for b in model.booms:
        for node, r in zip(b.nodes, b.refs):
            j = model.node_indices(node)
            ux[j[0]], uy[j[1]] = 1.0, 1.0
            ur[j] = [-r[1], r[0], -r[3], r[2]]
    if isinstance(hub, S.GuidedHub):
        return [hub.direction[0] * ux + hub.direction[1] * uy]
    return [ux, uy, ur]


def _set_pendulum_start_acceleration(model: A.Model) -> None:
    """Start accelerations from rest: the rigid-boom part of the consistent ones.

    The consistent a_0 = M^-1 F is singular at the root on fine meshes (see ``settings``), zero
    a_0 instead makes generalized-alpha's first step miss the pendulum's acceleration, a time
    shift O(dtau) of the whole deployment.  So a_0 = U (U^T M U)^-1 U^T F, the Galerkin projection
    of M a = F onto the columns of U: the rigid rotation of each deploying boom about its root
    (nodes: d/dtheta of the straight boom's positions and slope; U^T F is its drive's torque at
    rest) and the rigid motions of the whole system that the hub allows (U^T F = 0: the drives
    are internal), so that a_0 carries no momentum the forces do not give (zero in the flexible
    modes).  In the memo's symmetric cases the latter decouple from the booms' rotations.
    """
    booms = [b for b in model.booms if not b.boom.clamped]
    if not booms:
        return
    sd = model.mbs.systemData
    M = mass_matrix(model)
    columns, F = [], []
    for b in booms:
        u = np.zeros(sd.ODE2Size())
        h = b.boom.length / b.boom.n_el
        n = G.rot90(b.dref)
        t = (b.sense * n[0], b.sense * n[1])   # d/dtheta of the direction
        for i, node in enumerate(b.nodes):
            u[model.node_indices(node)] = [i * h * t[0], i * h * t[1], t[0], t[1]]
        columns.append(u)
        F.append(b.boom.drive_torque(0.0, 0.0, 0.0))   # at rest: straight, theta = 0
    for u in _rigid_modes(model):
        columns.append(u)
        F.append(0.0)
    U = np.array(columns).T
    a0 = U @ np.linalg.solve(U.T @ (M @ U), np.array(F))
    for c in (exu.ConfigurationType.Initial, exu.ConfigurationType.Current):
        sd.SetODE2Coordinates_tt(a0.tolist(), configuration=c)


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


def start_state(model: A.Model):
    """(q, v) at t = 0: booms straight and at rest relative to the hub, the hub at its start pose
    (a prescribed hub: the functions' values and rates)."""
    n = model.mbs.systemData.ODE2Size()
    q, v = np.zeros(n), np.zeros(n)
    if model.hub_node is None:
        return q, v
    pose, rate = A.start_pose(model.scenario.hub)
    q[model.node_indices(model.hub_node)] = pose
    v[model.node_indices(model.hub_node)] = rate
    for b in model.booms:   # rigid motion with the hub: v = v_hub + omega x (r - r_hub)
        for node, ref in zip(b.nodes, b.refs):
            rx, ry = ref[0] - pose[0], ref[1] - pose[1]
            v[model.node_indices(node)] = [rate[0] - rate[2] * ry, rate[1] + rate[2] * rx,
                                           -rate[2] * ref[3], rate[2] * ref[2]]
    return q, v


def run_stages(model: A.Model, *, dt: float | None = None, spectral_radius: float | None = None,
               end: S.End | None = None, deadline: float = math.inf, states: list | None = None,
               on_step=None) -> Run:
    """Run a scenario from its start state through every stage: deployment until a boom reaches
    its lock angle relative to the hub (located to full precision), its latch, the next stage ...,
    until ``end``.  dt, spectral_radius, end: None takes the scenario's.  states: a list that
    receives (stage, t, q, v) of every step (and of each stage's start and located end; the
    velocities before a latch's jump end a stage, those after it start the next).  RunFailure where
    it breaks down (``partial``: the Run so far).

    on_step: the user's own post-step function ``on_step(mbs, t)`` (Exudyn's signature; the run
    owns Exudyn's post-step hook, so a function set with ``mbs.SetPostStepUserFunction`` is
    replaced: pass it here instead).  It is called once per instant the run keeps, with the
    system in that state: at t = 0 (as Exudyn does), after every step of every stage, and at each
    located lock-up (before the latch's jump); never for the trial steps that locate a lock-up,
    a step that is redone, nor the restart after a latch.  Returning False ends the run there
    (Run.ended "stopped"); None or True goes on."""
    if on_step is not None and not callable(on_step):
        raise ParameterError(f"on_step must be a function on_step(mbs, t), got {on_step!r}")
    sc = model.scenario
    end = sc.end if end is None else end
    dt = sc.dt if dt is None else dt
    spectral_radius = sc.solver.spectral_radius if spectral_radius is None else spectral_radius
    model.set_deployed(locked=False)
    q, v = start_state(model)
    model.set_initial(q, v, fresh=True)
    if sc.solver.explicit:
        check_verlet_step(model, dt)
    else:
        _set_pendulum_start_acceleration(model)
    locked = {b.index for b in model.booms if b.boom.clamped}
    angles = RootAngles(model, q, v)
    stages, lockups = [], []
    info = {"reduced_steps": 0, "latch_energy_lost": 0.0, "kinetic_energy_lock": []}
    t, t_stop, from_rest, ended = 0.0, end.time, True, None
    sd = model.mbs.systemData
    tips = np.array([model.node_indices(b.nodes[-1])[:2] for b in model.booms]).ravel()
    limits = np.repeat([_BLOW_UP * b.boom.length for b in model.booms], 2)

    def pending():             # the booms still to lock (a free one never does)
        return [b for b in model.booms if b.index not in locked and not b.boom.free]

    while True:
        waiting = pending()
        state = {"blown": False}
        if states is not None:
            states.append((len(stages), t, np.array(q), np.array(model.coordinates()[1])))

        crossed = _crossing_test(model, waiting, angles)

        def go_on(qn):          # once per step: plain ndarray methods, not numpy's wrapper functions
            if not (np.abs(qn[tips]) < limits).all():
                state["blown"] = True
                return False
            # Exudyn calls the post-step function once at the start of a solve too: that state is
            # the one recorded above, and a second copy would shift the latch sensor's rows by one
            if states is not None and not (states[-1][0] == len(stages) and states[-1][1] == sd.GetTime()):
                states.append((len(stages), sd.GetTime(), qn.copy(), np.array(sd.GetODE2Coordinates_t())))
            return not crossed(qn)

        watch = StepWatch(model, dt, t_stop, deadline, go_on, on_step, restart=bool(stages))
        try:
            watch.solve(model, settings(dt, t, t_stop, spectral_radius, scenario=model.scenario,
                                        from_rest=from_rest))
        except RunFailure as err:
            if not np.all(np.abs(np.asarray(sd.GetODE2Coordinates())) < _BLOW_UP * max(
                    b.boom.length for b in model.booms)):
                err = RunFailure(Failure.BLOW_UP, f"motion blew up (|coordinate| > {_BLOW_UP} L): {err.reason}")
            raise _partial(err, stages, lockups, info, _read_sensors(model), t, frozenset(locked)) from None
        finally:
            info["reduced_steps"] += watch.reduced
        data = _read_sensors(model)
        if watch.timeout:
            raise _partial(RunFailure(Failure.WALL_CLOCK, watch.stopped_at()), stages, lockups, info, data, t,
                           frozenset(locked))
        if state["blown"]:
            raise _partial(RunFailure(Failure.BLOW_UP, f"motion blew up (|coordinate| > {_BLOW_UP} L) near "
                                      f"t = {watch.t_last:.4g}"), stages, lockups, info, data, t, frozenset(locked))
        if watch.user_stop:
            stages.append(Stage(t, watch.t_last, frozenset(locked), data))
            ended = "stopped"
            break
        q1, v1 = _state(model, exu.ConfigurationType.Current)
        if not waiting or angles.gap(model, waiting, q1, v1) < 0:   # reached t_stop
            stages.append(Stage(t, t_stop, frozenset(locked), data))
            ended = ended or ("no-lockup" if waiting and (end.event is not None) else "end-time")
            break
        # Redo the step that crossed from its start state, landing on the first crossing.
        data = _drop_last(data)
        q_n, v_n = _state(model, exu.ConfigurationType.StartOfStep)
        t_n = float(data[f"{model.boom.index}.root"][-1, 0]) if len(data[f"{model.boom.index}.root"]) else t
        try:
            h_star, q, v = locate(model, angles, q_n, v_n, t_n, dt, spectral_radius, waiting)
        except RunFailure as err:
            raise _partial(err, stages, lockups, info, data, t, frozenset(locked)) from None
        t_lock = t_n + h_star
        if states is not None:
            states[-1] = (len(stages), t_lock, q, v)
        now = [b for b in waiting if angles.gap(model, [b], q, v) >= -SIMULTANEOUS]
        data = _append(model, data, t_lock, q, v, solved=h_star > 0)
        stages.append(Stage(t, t_lock, frozenset(locked), data))
        for b in now:
            theta, theta_dot = model.root_angle(b, q, v)
            lockups.append(LockUp(boom=b.index, time=t_lock, theta_dot=theta_dot,
                                  w=model.tip_deflection(b, q, theta)))
            info.setdefault("lockup_residual", angles.at(b, theta) - b.boom.lock_angle)
            info.setdefault("lockup_last_step", h_star)
            try:
                check_lock_rate(theta_dot, _LOCK_RESOLUTION, f"boom {b.index}'s lock angle {b.boom.lock_angle:.6g}")
            except RunFailure as err:
                raise _partial(err, stages, lockups, info, None, t, frozenset(locked)) from None
        if on_step is not None and not user_step(on_step, model.mbs, t_lock, time_word(model)):   # the located state is current
            ended = "stopped"
            break
        ss = settings(dt, t_lock, t_lock + 1.0, spectral_radius, scenario=model.scenario)
        info["kinetic_energy_lock"].append(0.5 * float(v @ (mass_matrix(model) @ v)))
        v_plus, e_lost = latch(model, q, v, ss, now)
        info["latch_energy_lost"] += e_lost
        locked |= {b.index for b in now}
        angles.keep(model, pending(), q, v)   # the located state is the next stage's start
        model.set_initial(q, v_plus)
        t, from_rest, v = t_lock, False, v_plus
        if end.event == "first-locked" or (end.event == "all-locked" and not pending()):
            ended, t_stop = "event", t_lock + end.after
            if end.after == 0:
                break
    return Run(stages=tuple(stages), lockups=tuple(lockups), ended=ended, info=info)


def _append(model, data, t, q, v, solved: bool):
    """The sensor rows of state (q, v) at t added to a stage's records (the located lock-up).
    The latch torque (a rigid latch's is a constraint reaction, not a function of the state) and,
    with it, the root curvature sensor's row are the last rows of the last solve where that
    solve ended at the located state (``solved``, locate's final step), else the stage's last
    rows (h* = 0: the located state is the start of the step, already recorded)."""
    out = dict(data)
    for b in model.booms:
        for name in ("lock", "curvature"):
            key = f"{b.index}.{name}"
            if key in data:
                row = np.asarray(model.mbs.GetSensorStoredData(b.sensors[name])[-1]) if solved else data[key][-1]
                out[key] = np.vstack([data[key], [t, *row[1:]]])
    hub, hub_t = model.hub_pose(q, v)
    if model.hub_node is not None:
        out["hub.pose"] = np.vstack([data["hub.pose"], [t, *hub]])
        out["hub.rate"] = np.vstack([data["hub.rate"], [t, *hub_t]])
    for b in model.booms:
        i0, it = model.node_indices(b.nodes[0]), model.node_indices(b.nodes[-1])
        for name, row in (("root", q[i0]), ("root_t", v[i0]), ("tip", q[it])):
            out[f"{b.index}.{name}"] = np.vstack([data[f"{b.index}.{name}"], [t, *row]])
    return out


def _partial(err: RunFailure, stages, lockups, info, data, t, locked) -> RunFailure:
    """``err`` carrying the Run so far (its last stage from ``data``, when there is one)."""
    stages = list(stages)
    if data is not None and len(next(iter(data.values()), [])):
        stages.append(Stage(t, float(next(iter(data.values()))[-1, 0]), locked, data))
    err.partial = Run(stages=tuple(stages), lockups=tuple(lockups), ended="failed", info=info)
    return err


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


# --- the memo's case on top of the staged run ---------------------------------------------------

def _histories(model: A.Model, stage: Stage) -> Histories:
    """theta, v/L, w/L of boom A over one stage."""
    b = model.boom
    d = stage.data
    root, root_t, tip = d[f"{b.index}.root"], d[f"{b.index}.root_t"], d[f"{b.index}.tip"]
    n = len(root)
    hub = d["hub.pose"][:, 1:] if "hub.pose" in d else np.zeros((n, 3))
    hub_t = d["hub.rate"][:, 1:] if "hub.rate" in d else np.zeros((n, 3))
    L = b.boom.length
    theta, w = np.empty(n), np.empty(n)
    for k in range(n):
        theta[k] = A.root_angle(b, root[k, 1:], root_t[k, 1:], hub[k], hub_t[k])[0]
        w[k] = A.tip_deflection(b, root[k, 1:], tip[k, 1:], theta[k], hub[k]) / L
    return Histories(tau=root[:, 0], theta=theta, v=root[:, 2] / L, w=w)


def _post_lock(model: A.Model, stage: Stage, window: float, omega_1: float, reduced: int) -> PostLock:
    """M_R / (EI/L) of boom A after lock-up, two ways: EI times the curvature at the root of the
    first element (memo's M_R = EI W_ss(0)) and the moment the latch applies to the root
    (assembly.latch_moment)."""
    b = model.boom
    kappa, torque = stage.data[f"{b.index}.curvature"], stage.data[f"{b.index}.lock"]
    scale = b.boom.EI / b.boom.length
    M_R = -b.sense * b.boom.EI * kappa[:, 1] / scale
    M_lock = A.latch_moment(b, torque[:, -1]) / scale
    if not (np.all(np.isfinite(M_R)) and np.all(np.isfinite(M_lock))):
        raise RunFailure(Failure.BLOW_UP, "post-lock-up motion is not finite")
    info = {"omega_1": omega_1, "M_R_peak_lock_torque": float(np.max(np.abs(M_lock))),
            "M_R_max_difference": float(np.max(np.abs(M_R - M_lock))), "reduced_steps": reduced}
    return PostLock(tau=kappa[:, 0], M_R=M_R, M_R_peak=float(np.max(np.abs(M_R))), window=window, info=info)


def simulate(model: A.Model, case: Case, *, dtau: float, tau_max: float,
             post_lock_periods: float | None = None, spectral_radius: float = 0.8,
             wall_limit: float = WALL_LIMIT, on_step=None) -> Deployment:
    """Deploy a built model of the memo's case from rest, locate lock-up, latch, and optionally
    vibrate after it (the staged run, ``run_stages``, with the memo's outputs of boom A).

    Fixed steps dtau; only a step whose Newton diverges is halved (at most _MAX_HALVINGS times,
    counted in info["reduced_steps"]); a breakdown gives Status.FAILED with its Failure and
    Exudyn's reason; wall_limit [s] bounds deployment plus post-lock-up run (checked once per step).
    on_step: the user's own post-step function, as in ``run_stages`` (False ends the run there).
    """
    start = time.perf_counter()
    s = model.spec
    info = {"n_el": s.n_el, "dtau": dtau, "axial_factor": s.axial_factor, "full": s.full,
            "spectral_radius": spectral_radius, "latch": "rigid-plastic" if s.latch.rigid else
            f"compliant k={s.latch.stiffness} c={s.latch.damping}", "n_ode2": model.mbs.systemData.ODE2Size()}
    try:
        fields = _deploy(model, info, dtau=dtau, tau_max=tau_max, post_lock_periods=post_lock_periods,
                         spectral_radius=spectral_radius, deadline=start + wall_limit, on_step=on_step)
    except RunFailure as err:
        fields = {"status": Status.FAILED, "reason": err.reason, "failure": err.failure,
                  "histories": err.histories}
    info["wall_time_s"] = time.perf_counter() - start
    return Deployment(case=case, model="exudyn", info=info, **fields)


def _deploy(model: A.Model, info: dict, *, dtau, tau_max, post_lock_periods, spectral_radius, deadline,
            on_step=None) -> dict:
    """The Deployment's fields of the memo's run, or RunFailure."""
    window = omega_1 = None
    if post_lock_periods is not None:
        omega_1 = locked_frequency(model.spec)
        window = post_lock_periods * 2 * math.pi / omega_1
    end = S.End(time=tau_max, event="all-locked", after=0.0 if window is None else window)
    try:
        r = run_stages(model, dt=dtau, spectral_radius=spectral_radius, end=end, deadline=deadline, on_step=on_step)
    except RunFailure as err:
        run = err.partial
        info["reduced_steps"] = run.info["reduced_steps"]
        hist = _histories(model, run.stages[0]) if run.stages else None
        if not run.lockups:
            where = "" if hist is None or err.failure is not Failure.BLOW_UP else f" near tau = {hist.tau[-1]:.4g}"
            raise RunFailure(err.failure, err.reason + where + (" before lock-up" if err.failure is Failure.WALL_CLOCK
                                                                 else ""), hist) from None
        lock = _lock_fields(model, run)
        if err.failure is Failure.UNDETERMINED_LOCK:
            raise RunFailure(err.failure, err.reason, hist) from None
        return {"status": Status.FAILED, "reason": f"post-lock-up: {err.reason}", "failure": err.failure, **lock,
                "histories": hist}
    info["reduced_steps"] = r.info["reduced_steps"]
    hist = _histories(model, r.stages[0])
    if not r.lockups:
        until = f"tau = {hist.tau[-1]:.6g}, where on_step stopped the run" if r.ended == "stopped" else \
            f"tau_max = {tau_max}"
        return {"status": Status.NO_LOCKUP, "reason": f"theta stayed below pi/2 up to {until}", "histories": hist}
    info.update({k: r.info[k] for k in ("lockup_residual", "lockup_last_step", "latch_energy_lost")})
    info["kinetic_energy_lock"] = r.info["kinetic_energy_lock"][0]
    lock = _lock_fields(model, r)
    pl = None
    if window is not None:
        try:
            pl = _post_lock(model, r.stages[-1], window, omega_1, r.info["reduced_steps"])
        except RunFailure as err:
            return {"status": Status.FAILED, "reason": f"post-lock-up: {err.reason}", "failure": err.failure,
                    **lock, "histories": hist}
    fragile = fragile_passage(hist)
    return {"status": Status.LOCKED, "reason": f"theta reached pi/2 at tau = {lock['tau_D']:.12g}", **lock,
            "histories": hist, "post_lock": pl, "warnings": (fragile,) if fragile else ()}


def _lock_fields(model: A.Model, run: Run) -> dict:
    """tau_D, w_lock, theta_dot_lock, v_lock of boom A."""
    a = next(x for x in run.lockups if x.boom == model.boom.index)
    root = run.stages[0].data[f"{model.boom.index}.root"]
    return {"tau_D": a.time, "w_lock": a.w / model.boom.boom.length, "theta_dot_lock": a.theta_dot,
            "v_lock": float(root[-1, 2]) / model.boom.boom.length}


def check_run(*, dtau, tau_max, post_lock_periods, spectral_radius, wall_limit=WALL_LIMIT) -> None:
    """Validate the run options; the message names the parameter."""
    check_tau_max("tau_max", tau_max)
    if positive("dtau", dtau) >= tau_max:
        raise ParameterError(f"dtau must be < tau_max = {tau_max:g}, got {dtau:g}")
    if post_lock_periods is not None:
        check_periods("post_lock_periods", post_lock_periods)
    if not 0 <= real("spectral_radius", spectral_radius) <= 1:
        raise ParameterError(f"spectral_radius must be in [0, 1], got {spectral_radius}")
    positive("wall_limit", wall_limit)


def estimated_cost(case: Case, *, n_el: int, dtau: float, tau_max: float,
                   post_lock_periods: float | None = None, full: bool = False) -> tuple[float, float]:
    """(element-steps, the longest stage's step count) of a run at most: deployment up to tau_max,
    then the post-lock window (boomdeploy.cost.rayleigh_frequency)."""
    steps = tau_max / dtau
    post = 0.0
    if post_lock_periods is not None:
        post = post_lock_periods * 2 * math.pi / rayleigh_frequency(case) / dtau
    return (2 if full else 1) * n_el * (steps + post), max(steps, post)

