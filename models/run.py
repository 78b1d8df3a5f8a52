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
from dataclasses import replace

import exudyn as exu
import numpy as np
from scipy.linalg import eigh
from scipy.optimize import brentq

from boomdeploy.case import Case, ParameterError, positive, real
from boomdeploy.result import (Deployment, Failure, Histories, PostLock, RunFailure, Status, check_lock_rate,
                               check_periods, fragile_passage)

from . import build as B

_BLOW_UP = 1e3          # |coordinate| / L beyond which the motion has blown up
_LOCK_RESOLUTION = 1e-6 # theta' at a crossing below which Newton's tolerance decides its time
_NEWTON_RTOL = 1e-6     # Newton relative tolerance: 1e-8 (Exudyn's default) costs up to 2.5x the time
                        # and moves tau_D, w_lock by < 2e-7, 1000x below the discretisation error
                        # (tests/test_models.py::test_newton_tolerance_is_converged)
_NEWTON_ATOL = 1e-10    # Newton absolute tolerance (Exudyn default), raised to the round-off floor
_FLOOR_FACTOR = 10.0    # absolute tolerance / estimated round-off floor of the residual
WALL_LIMIT = 600.0      # s: default wall-clock guard of one deployment run
_MAX_HALVINGS = 6       # fallback step halvings of a step whose Newton diverges
COST_LIMIT = 5e7        # element-steps beyond which a run needs allow_expensive: 300x the default run's
                        # bound (n_el = 16, dtau = 1e-3, tau_max = 10), ~4 min at the ~5 us an
                        # element-step costs (bench/bench_models.py, table 2: us/step/n_el)
MAX_STEPS = 2**31 - 1   # Exudyn counts steps in a 32-bit int: more wrap round to nonsense times


def residual_floor(s: B.Spec) -> float:
    """Round-off floor of Exudyn's Newton residual (2-norm of the ODE2 forces), scaled units.

    The axial terms of the cable residual are EA/h times coordinates of size L, so their
    rounding error is ~ eps EA/h L per coordinate, ~ eps EA/h L sqrt(n) in the 2-norm
    (n coordinates).  With EA = 1e5 EI/L^2 and n_el = 64 that is ~2e-8 (measured stagnation:
    ~5e-9), far above Exudyn's absolute tolerance 1e-10, while the driving spring torque is
    k pi/2 (0.016 for k = 0.01), so 1e-8 of it is below the floor too: Newton stagnates and
    fails after 25 iterations.  This floor is the scale for the absolute tolerance.
    """
    u = s.units
    n = 4 * (s.n_el + 1) * (2 if s.full else 1)
    EA, h = s.axial_factor * u.EI / u.L**2, u.L / s.n_el
    return float(np.finfo(float).eps * EA / h * u.L * math.sqrt(n))


def settings(dtau: float, tau0: float, tau1: float, spectral_radius: float, *,
             spec: B.Spec | None = None, from_rest: bool = False) -> exu.SimulationSettings:
    """Generalized-alpha settings with fixed steps, no files, sensors recorded at every step.

    spec: scales the Newton absolute tolerance to the residual's round-off floor (see
    ``residual_floor``); from_rest: the start of deployment, where the initial accelerations
    are not computed (a_0 = 0, see docs/models.md): the preload torque k pi/2, applied suddenly
    to the root slope coordinates, gives them accelerations growing like n_el^3 (slope
    coordinates carry mass ~ rho h^3), and generalized-alpha's predictor puts h^2 a_0 into the
    first guess, far outside Newton's convergence region on fine meshes.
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
    ti.newton.relativeTolerance = _NEWTON_RTOL
    ti.newton.absoluteTolerance = _NEWTON_ATOL if spec is None else \
        max(_NEWTON_ATOL, _FLOOR_FACTOR * residual_floor(spec))
    # Fixed steps dtau.  Only where Newton truly diverges (e.g. the first step at k = 100, zeta = 0,
    # n_el = 64, dtau = 2e-3: the root element turns too far in one step) Exudyn halves that step,
    # at most _MAX_HALVINGS times, then fails; the runs count such steps (info["reduced_steps"]).
    ti.adaptiveStep = True
    ti.minimumStepSize = dtau / 2**_MAX_HALVINGS
    ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    ss.linearSolver.reuseAnalyzedPattern = True   # one sparsity pattern per run: analyse once
    return ss


class Sigint:
    """Ctrl-C during Exudyn solves, counted instead of raised.

    Exudyn catches every exception raised in a Python user function (the post-step function, a
    spring law) and turns it into a failed solve: a KeyboardInterrupt would become a FAILED
    result with its traceback as reason.  So, while ``deferred()`` is active and Python's own
    SIGINT handler is in place (the main thread), the first Ctrl-C only counts; the post-step
    function (StepWatch) stops the solve at the end of the step and ``_solve`` raises
    KeyboardInterrupt once Exudyn returns.  A second one raises at once.  Elsewhere (a pool worker
    that ignores SIGINT, a thread, a custom handler) the handler is left alone."""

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
            if self.count > 1:
                raise KeyboardInterrupt

        previous = signal.signal(signal.SIGINT, handler)
        try:
            yield
        finally:
            signal.signal(signal.SIGINT, previous)


def _solve(model: B.Model, ss, sigint: Sigint | None = None) -> None:
    """Run Exudyn's implicit solver; RunFailure(SOLVER) when it breaks down, KeyboardInterrupt
    after it when Ctrl-C came during it (``sigint``: the count a post-step function reads)."""
    sigint = Sigint() if sigint is None else sigint
    solver = exu.MainSolverImplicitSecondOrder()
    with sigint.deferred():
        try:
            ok = solver.SolveSystem(model.mbs, ss)
        except Exception as err:   # Exudyn raises on singular Jacobians and similar
            if sigint.count:
                raise KeyboardInterrupt from None
            raise RunFailure(Failure.SOLVER, f"Exudyn solver raised: {err}".strip()) from None
    if sigint.count:
        raise KeyboardInterrupt
    if not ok:
        raise RunFailure(Failure.SOLVER, f"Exudyn solver failed at tau = {model.mbs.systemData.GetTime():.6g}: "
                                         f"{solver.GetErrorString()}".strip())


class StepWatch:
    """Post-step function: counts steps shorter than dtau (Exudyn's fallback halving), stops the
    run at a wall-clock deadline, on Ctrl-C (``Sigint``), or when ``go_on(q)`` is False (q: ODE2
    coordinates)."""

    def __init__(self, model, dtau, tau1, deadline, go_on=None):
        self.sd, self.dtau, self.tau1, self.deadline, self.go_on = \
            model.mbs.systemData, dtau, tau1, deadline, go_on
        self.t_last, self.reduced, self.timeout = None, 0, False
        self.sigint, self.start = Sigint(), time.perf_counter()

    def __call__(self, mbs, t):
        if self.t_last is not None and t - self.t_last < (1 - 1e-9) * self.dtau \
                and t < self.tau1 - 1e-9 * self.dtau:
            self.reduced += 1
        self.t_last = t
        if self.sigint.count:
            return False
        if time.perf_counter() > self.deadline:
            self.timeout = True
            return False
        return True if self.go_on is None else self.go_on(self.sd.GetODE2Coordinates())

    def solve(self, model, ss) -> None:
        ti = ss.timeIntegration       # the fixed step is the interval over the step count, <= dtau
        self.dtau = (ti.endTime - ti.startTime) / ti.numberOfSteps
        model.mbs.SetPostStepUserFunction(self)
        try:
            _solve(model, ss, self.sigint)
        finally:
            model.mbs.SetPostStepUserFunction(0)

    def stopped_at(self) -> str:
        """Where a wall-clock stop happened: the last step's tau (from the post-step function,
        not Exudyn's system time) and the seconds spent."""
        return (f"wall-clock limit reached at tau = {self.t_last:.6g} (step {self.dtau:.3g}) after "
                f"{time.perf_counter() - self.start:.0f} s")


def _sensor(model, name):
    return model.mbs.GetSensorStoredData(model.boom.sensors[name])


def _histories(model: B.Model, tau0: float) -> Histories:
    """theta, v/L, w/L of boom A from the sensors of the last solve (tau shifted to start at tau0)."""
    b = model.boom
    root, root_t, tip = (_sensor(model, n) for n in ("root", "root_t", "tip"))
    out = np.array([B.kinematics(b.side, r[1:], rt[1:], t[1:], model.spec.units.L)
                    for r, rt, t in zip(root, root_t, tip)])
    tau = tau0 + root[:, 0] - root[0, 0]
    return Histories(tau=tau, theta=out[:, 0], v=out[:, 2], w=out[:, 3])


def _join(a: Histories, b: Histories) -> Histories:
    """a then b, where b starts at a's last time (that sample is not repeated)."""
    return Histories(*(np.concatenate([getattr(a, f), getattr(b, f)[1:]])
                       for f in ("tau", "theta", "v", "w")))


def _state(model, configuration):
    q, v = model.coordinates(configuration)
    return np.array(q), np.array(v)


def _step(model: B.Model, q, v, tau0, h, spectral_radius):
    """One restarted step of size h from state (q, v) at tau0: (theta - pi/2, q1, v1)."""
    model.set_initial(q, v)
    model.mbs.SetPostStepUserFunction(0)
    _solve(model, settings(h, tau0, tau0 + h, spectral_radius, spec=model.spec))
    q1, v1 = _state(model, exu.ConfigurationType.Current)
    return model.outputs(q1, v1)[0] - math.pi / 2, q1, v1


def locate(model: B.Model, q, v, tau0, dtau, spectral_radius):
    """The step size h* in (0, 2 dtau] with theta(tau0 + h*) = pi/2, and the state there.

    theta(tau0) < pi/2 <= theta(tau0 + dtau) on the main run; the restarted step may differ
    slightly, hence the bracket is widened to 2 dtau if needed.  Returns (h*, q*, v*).
    """
    hi = dtau
    for _ in range(2):
        if _step(model, q, v, tau0, hi, spectral_radius)[0] >= 0:
            break
        hi *= 2
    else:
        raise RunFailure(Failure.LOCKUP_LOST, "lock-up crossing lost when the last step was redone")
    lo = 1e-9 * dtau   # f(0) would be a zero-length step: theta(tau0) - pi/2 < 0 is known
    try:
        h_star = brentq(lambda h: _step(model, q, v, tau0, h, spectral_radius)[0], lo, hi, xtol=1e-13,
                        rtol=4 * np.finfo(float).eps, maxiter=60)
    except RuntimeError:
        raise RunFailure(Failure.LOCKUP_LOST, "Brent iteration on the lock-up step did not converge") from None
    _, q1, v1 = _step(model, q, v, tau0, h_star, spectral_radius)
    return h_star, q1, v1


def latch(model: B.Model, q, v, settings_):
    """Lock the root(s) at state (q, v); returns (v after the latch, kinetic energy lost).

    Rigid latch, perfectly plastic: v+ = v - M^-1 G^T (G M^-1 G^T)^-1 G v with G the Jacobian of
    all constraints once locked, i.e. the impulse acts only through the constraints (G^T lambda),
    so the momentum u^T M v of every motion u the locked system allows (G u = 0) is unchanged and
    G v+ = 0.  A compliant latch engages without a jump.
    """
    model.set_initial(q, v)
    model.set_deployed(locked=True)
    if not model.spec.latch.rigid:
        return v, 0.0
    M, _, _, Ct = model.mbs.ComputeLinearizedSystem(settings_, returnConstraintJacobian=True)[:4]
    G = np.asarray(Ct).T
    G = G[np.abs(G).sum(axis=1) > 0]          # JointGeneric keeps rows for its free axes
    MiGt = np.linalg.solve(M, G.T)
    v_plus = v - MiGt @ np.linalg.solve(G @ MiGt, G @ v)
    dv = v - v_plus
    return v_plus, 0.5 * float(dv @ M @ dv)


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


def post_lock(model: B.Model, tau_D: float, periods: float, dtau: float, spectral_radius: float,
              deadline: float = math.inf) -> PostLock:
    """Vibration after lock-up for ``periods`` first-mode periods (RunFailure where it breaks down).

    M_R / (EI/L) two ways: EI times the curvature at the root of the first element (memo's
    M_R = EI W_ss(0)) and minus the lock's reaction torque on the root (the wall moment).
    """
    omega_1 = locked_frequency(model.spec)
    window = periods * 2 * math.pi / omega_1
    watch = StepWatch(model, dtau, tau_D + window, deadline)
    try:
        watch.solve(model, settings(dtau, tau_D, tau_D + window, spectral_radius, spec=model.spec))
    except RunFailure as err:
        raise RunFailure(err.failure, f"post-lock-up: {err.reason}") from None
    if watch.timeout:
        raise RunFailure(Failure.WALL_CLOCK, f"post-lock-up: {watch.stopped_at()}")
    b, u = model.boom, model.spec.units
    kappa, torque = _sensor(model, "curvature"), _sensor(model, "lock")
    tau = tau_D + kappa[:, 0] - kappa[0, 0]
    M_R = b.side * u.EI * kappa[:, 1] / (u.EI / u.L)
    M_lock = -b.side * torque[:, -1] / (u.EI / u.L)
    if not (np.all(np.isfinite(M_R)) and np.all(np.isfinite(M_lock))):
        raise RunFailure(Failure.BLOW_UP, "post-lock-up motion is not finite")
    peak = float(np.max(np.abs(M_R)))
    info = {"omega_1": omega_1, "M_R_peak_lock_torque": float(np.max(np.abs(M_lock))),
            "M_R_max_difference": float(np.max(np.abs(M_R - M_lock))), "reduced_steps": watch.reduced}
    return PostLock(tau=tau, M_R=M_R, M_R_peak=peak, window=window, info=info)


def _set_pendulum_start_acceleration(model: B.Model) -> None:
    """Start accelerations from rest: the rigid-boom rotation part of the consistent ones.

    The consistent a_0 = M^-1 F is singular at the root on fine meshes (see ``settings``), zero
    a_0 instead makes generalized-alpha's first step miss the pendulum's acceleration, a time
    shift O(dtau) of the whole deployment.  So a_0 = u (u.F)/(u.M.u) with u the rigid rotation of
    every boom about its root (nodes: d/dtheta of (s sin th, s cos th) and of the slope): the
    Galerkin projection of M a = F onto that mode, zero in the flexible modes.
    """
    sd = model.mbs.systemData
    ss = settings(1.0, 0.0, 1.0, 0.8)
    M = np.asarray(model.mbs.ComputeLinearizedSystem(ss)[0])
    u = np.zeros(sd.ODE2Size())
    h = model.spec.units.L / model.spec.n_el
    for b in model.booms:
        for i, node in enumerate(b.nodes):
            u[model.node_indices(node)] = [b.side * i * h, 0.0, b.side, 0.0]
    # F: generalized forces at rest = ODE2 right-hand side, here the spring torque on the root slopes
    torque = np.zeros_like(u)
    for b in model.booms:
        torque[model.node_indices(b.nodes[0])[2]] = b.side   # moment pair on slope_x, |slope| = 1
    uF = model.spec.units.kbar * math.pi / 2 * float(u @ torque) if model.spec.spring_law is None \
        else float(u @ torque) * float(model.spec.spring_law(0.0, 0.0))
    a0 = u * uF / float(u @ M @ u)
    for c in (exu.ConfigurationType.Initial, exu.ConfigurationType.Current):
        sd.SetODE2Coordinates_tt(a0.tolist(), configuration=c)


def simulate(model: B.Model, case: Case, *, dtau: float, tau_max: float,
             post_lock_periods: float | None = None, spectral_radius: float = 0.8,
             wall_limit: float = WALL_LIMIT) -> Deployment:
    """Deploy a built model from rest, locate lock-up, latch, and optionally vibrate after it.

    Fixed steps dtau; only a step whose Newton diverges is halved (at most _MAX_HALVINGS times,
    counted in info["reduced_steps"]); a breakdown gives Status.FAILED with its Failure and
    Exudyn's reason; wall_limit [s] bounds deployment plus post-lock-up run (checked once per step).
    """
    start = time.perf_counter()
    s = model.spec
    info = {"n_el": s.n_el, "dtau": dtau, "axial_factor": s.axial_factor, "full": s.full,
            "spectral_radius": spectral_radius, "latch": "rigid-plastic" if s.latch.rigid else
            f"compliant k={s.latch.stiffness} c={s.latch.damping}", "n_ode2": model.mbs.systemData.ODE2Size()}
    try:
        fields = _run(model, info, dtau=dtau, tau_max=tau_max, post_lock_periods=post_lock_periods,
                      spectral_radius=spectral_radius, deadline=start + wall_limit)
    except RunFailure as err:
        fields = {"status": Status.FAILED, "reason": err.reason, "failure": err.failure,
                  "histories": err.histories}
    info["wall_time_s"] = time.perf_counter() - start
    return Deployment(case=case, model="exudyn", info=info, **fields)


def _run(model: B.Model, info: dict, *, dtau, tau_max, post_lock_periods, spectral_radius, deadline) -> dict:
    """The stages of ``simulate``: the Deployment's fields, or RunFailure."""
    s = model.spec
    model.set_deployed(locked=False)
    q0 = np.zeros(model.mbs.systemData.ODE2Size())
    model.set_initial(q0, q0)
    _set_pendulum_start_acceleration(model)
    i_slope_y = int(model.node_indices(model.boom.nodes[0])[3])
    i_tip = [int(i) for i in model.node_indices(model.boom.nodes[-1])[:2]]
    state = {"blown": False}
    sd = model.mbs.systemData

    def before_lockup(q):
        # once per step: go on while theta < pi/2, i.e. root slope_y > 0; stop on blow-up
        sy = 1.0 + q[i_slope_y]
        if not (abs(sy) < _BLOW_UP and abs(q[i_tip[0]]) < _BLOW_UP and abs(q[i_tip[1]]) < _BLOW_UP):
            state["blown"] = True
            return False
        return sy > 0

    watch = StepWatch(model, dtau, tau_max, deadline, before_lockup)
    try:
        watch.solve(model, settings(dtau, 0.0, tau_max, spectral_radius, spec=s, from_rest=True))
    except RunFailure as err:
        if not np.all(np.abs(np.asarray(sd.GetODE2Coordinates())) < _BLOW_UP):
            raise RunFailure(Failure.BLOW_UP, f"motion blew up (|coordinate| > {_BLOW_UP} L): {err.reason}") from None
        raise
    finally:
        info["reduced_steps"] = watch.reduced
    hist = _histories(model, 0.0)
    if watch.timeout:
        raise RunFailure(Failure.WALL_CLOCK, f"{watch.stopped_at()} before lock-up", hist)
    if state["blown"] or not np.all(np.isfinite(hist.w)):
        raise RunFailure(Failure.BLOW_UP, f"motion blew up (|coordinate| > {_BLOW_UP} L) near tau = "
                                          f"{hist.tau[-1]:.4g}", hist)
    if hist.theta[-1] < math.pi / 2:
        return {"status": Status.NO_LOCKUP, "reason": f"theta stayed below pi/2 up to tau_max = {tau_max}",
                "histories": hist}
    # Redo the step that crossed pi/2 from its start state, landing on the crossing.
    hist = Histories(*(getattr(hist, f)[:-1] for f in ("tau", "theta", "v", "w")))
    q_n, v_n = _state(model, exu.ConfigurationType.StartOfStep)
    tau_n = float(hist.tau[-1])
    try:
        h_star, q, v = locate(model, q_n, v_n, tau_n, dtau, spectral_radius)
    except RunFailure as err:
        raise RunFailure(err.failure, err.reason, hist) from None
    tau_D = tau_n + h_star
    theta, theta_dot, v_L, w_L = model.outputs(q, v)
    hist = _join(hist, Histories(np.array([tau_n, tau_D]), np.array([hist.theta[-1], theta]),
                                 np.array([hist.v[-1], v_L]), np.array([hist.w[-1], w_L])))
    info["lockup_residual"] = theta - math.pi / 2
    info["lockup_last_step"] = h_star
    try:
        check_lock_rate(theta_dot, _LOCK_RESOLUTION)
    except RunFailure as err:
        raise RunFailure(err.failure, err.reason, hist) from None
    lock = {"tau_D": tau_D, "w_lock": w_L, "theta_dot_lock": theta_dot, "v_lock": v_L}

    ss = settings(dtau, tau_D, tau_D + 1.0, spectral_radius, spec=s)
    v_plus, e_lost = latch(model, q, v, ss)
    info["latch_energy_lost"] = e_lost
    info["kinetic_energy_lock"] = 0.5 * float(v @ _mass(model, ss) @ v)
    model.set_initial(q, v_plus)
    pl = None
    if post_lock_periods is not None:
        try:
            pl = post_lock(model, tau_D, post_lock_periods, dtau, spectral_radius, deadline)
        except RunFailure as err:     # the deployment stands; what failed came after it
            return {"status": Status.FAILED, "reason": err.reason, "failure": err.failure, **lock,
                    "histories": hist}
    fragile = fragile_passage(hist)
    return {"status": Status.LOCKED, "reason": f"theta reached pi/2 at tau = {tau_D:.12g}", **lock,
            "histories": hist, "post_lock": pl, "warnings": (fragile,) if fragile else ()}


def _mass(model, ss):
    return model.mbs.ComputeLinearizedSystem(ss)[0]


def check_run(*, dtau, tau_max, post_lock_periods, spectral_radius, wall_limit=WALL_LIMIT) -> None:
    """Validate the run options; the message names the parameter."""
    positive("dtau", dtau)
    if dtau >= real("tau_max", tau_max):
        raise ParameterError(f"dtau must be < tau_max = {tau_max:g}, got {dtau:g}")
    if post_lock_periods is not None:
        check_periods("post_lock_periods", post_lock_periods)
    if not 0 <= real("spectral_radius", spectral_radius) <= 1:
        raise ParameterError(f"spectral_radius must be in [0, 1], got {spectral_radius}")
    positive("wall_limit", wall_limit)


def estimated_cost(case: Case, *, n_el: int, dtau: float, tau_max: float,
                   post_lock_periods: float | None = None, full: bool = False) -> tuple[float, float]:
    """(element-steps, the longest stage's step count) of a run at most: deployment up to tau_max,
    then the post-lock window.  The window uses Rayleigh's first frequency of a cantilever with a
    tip mass, omega_1^2 = 3 EI / (L^3 (m_tip + 0.2357 m_boom)) (Blevins, Formulas for Natural
    Frequency and Mode Shape, table 8-1), in tau units Omega_1^2 = 3 H1 / (k (m_T + 0.2357)):
    within 3 % of the locked boom's for m_T = 0, exact as m_T grows."""
    steps = tau_max / dtau
    post = 0.0
    if post_lock_periods is not None:
        omega_1 = math.sqrt(3 * case.H1 / (case.k * (case.m_T + 0.2357)))
        post = post_lock_periods * 2 * math.pi / omega_1 / dtau
    return (2 if full else 1) * n_el * (steps + post), max(steps, post)

