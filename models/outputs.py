"""Outputs of a scenario's run, kept over every stage (deployment, each lock-up, post-lock), and
the entry point ``simulate_scenario`` that runs a Scenario and decides its status once.

Histories (one value per step, every stage; names with the boom's index in brackets):

- ``theta[i]``, ``theta_dot[i]``: root angle of boom i relative to the hub and its rate;
- ``w[i]``: tip deflection in the root frame (the memo's w: (r_tip - r_root) . e2, positive when
  the tip lags the root's rotation); ``tip_x_hub[i]``, ``tip_y_hub[i]``: the tip relative to the
  hub's reference point, in the hub frame;
- ``M_root[i]``: root bending moment EI kappa(0) in the theta sense (memo's M_R = EI W_ss(0));
  ``M_latch[i]``: the same moment the second way, the moment the latch applies to the root
  (assembly.latch_moment; nan before the boom locks and for NoLatch);
- ``hub_x``, ``hub_y``, ``hub_angle``;
- ``kinetic_energy``, ``P_x``, ``P_y`` (linear momentum), ``H`` (angular momentum about the
  origin): u^T M v with u the whole system's rigid motions (M is constant for these elements); a
  prescribed hub has no mass, so with one these are the booms' (and tips') alone;
  ``strain_energy`` of the booms (bending EI kappa^2/2 and axial EA eps^2/2 over the cubic
  Hermite centre line, Gauss quadrature; kappa = r' x r'' / |r'|^2 as Exudyn's) and
  ``spring_energy`` of the active drive springs, stops and spring latches (torque drives and
  laws have no potential: their work is the user's to add).

Shapes: node positions of every boom at requested instants (the nearest step).
Nondimensional values divide by the scenario's Scales (time, length, moment; energy as moment).
The result types (ScenarioResult, Shape, LockUp) live in boomdeploy.result, the shared home.
"""
from __future__ import annotations

import math
import time
import numpy as np

from .. import scenario as S
from ..case import ParameterError, positive, real
from ..result import KINDS, Caveat, Concern, Failure, ScenarioResult, Shape, Status

from . import assembly as A
from . import geometry as G
from . import hubs as HK
from . import latches as LK
from .budget import WALL_LIMIT, check_budget
from .hubs import HUB_INERTIA_MIN, booms_inertia  # noqa: F401  (their home is models.hubs)
from .solver import mass_matrix
from .stages import EndReason, Run, StagedRunFailure, run_stages

def _boom_nodes(b: A.BoomItems, Q) -> np.ndarray:
    """Absolute node coordinates (x, y, slope_x, slope_y) of boom b: samples x nodes x 4."""
    return np.asarray(b.refs)[None] + Q[:, np.array(b.ltg)]


def _gauss(n):
    x, w = np.polynomial.legendre.leggauss(n)
    return (x + 1) / 2, w / 2


_GAUSS_AXIAL, _GAUSS_BENDING = _gauss(5), _gauss(3)


def strain_energy(b: A.BoomItems, X) -> np.ndarray:
    """Elastic energy of boom b per sample: over its elements the integral of EI kappa^2/2 +
    EA eps^2/2, the centre line the cubic Hermite interpolation of the nodes' positions and slopes
    (the ANCF cable's own), kappa as Exudyn's (``geometry.curvature``), eps = |r'| - 1, each with the
    cable's own Gauss rule (ObjectANCFCable2D, useReducedOrderIntegration = 0: order 9, 5 points,
    for the axial and order 5, 3 points, for the bending virtual work), so that it is the discrete
    potential whose gradient Exudyn's elastic forces are."""
    h = b.boom.length / b.boom.n_el
    EA, EI = A.axial_stiffness(b.boom), b.boom.EI
    U = np.zeros(len(X))
    xi = np.concatenate([_GAUSS_AXIAL[0], _GAUSS_BENDING[0]])   # both rules in one evaluation
    a = len(_GAUSS_AXIAL[0])
    for e in range(b.boom.n_el):
        kappa, n1 = G.curvature(X[:, e], X[:, e + 1], xi, h)
        U += h * ((0.5 * EA * (n1[:, :a] - 1) ** 2) @ _GAUSS_AXIAL[1] + (0.5 * EI * kappa[:, a:] ** 2) @ _GAUSS_BENDING[1])
    return U


def pin_energy(model: A.Model, b: A.BoomItems, X, hub) -> np.ndarray:
    """Elastic energy of boom b's root pin per sample: k |root node - pin point on the hub|^2 / 2
    where the pin is a spring (assembly.pin_stiffness; zero where it is a joint)."""
    k = A.pin_stiffness(b.boom, model.scenario.solver.explicit)
    if k is None:
        return np.zeros(len(X))
    c, s_ = np.cos(hub[:, 2]), np.sin(hub[:, 2])
    rx, ry = b.boom.root
    dx = X[:, 0, 0] - (hub[:, 0] + c * rx - s_ * ry)
    dy = X[:, 0, 1] - (hub[:, 1] + s_ * rx + c * ry)
    return 0.5 * k * (dx**2 + dy**2)


def spring_energy(b: A.BoomItems, theta, locked) -> np.ndarray:
    """Energy of boom b's active root springs per sample (``locked``: bool per sample): the drives'
    potentials (spring, stop) before lock-up (or with NoLatch), the spring latch after it."""
    kind = LK.of(b.boom.latch)
    drive, latch = b.boom.drive_potential(theta), kind.energy(b.boom.latch, theta, b.boom.lock_angle)
    return np.where(~locked | kind.keeps_drive, drive, latch)


def histories(model: A.Model, states: list, locked_at: dict) -> tuple:
    """(t, stage, series) from the run's states; ``locked_at``: boom -> stage from which it is locked."""
    M = mass_matrix(model)
    t = np.array([s.t for s in states])
    stage = np.array([s.stage for s in states])
    Q, V = np.array([s.q for s in states]), np.array([s.v for s in states])
    N = len(t)
    if model.hub_node is None:
        hub, hub_t = np.zeros((N, 3)), np.zeros((N, 3))
    else:
        i = model.node_indices(model.hub_node)
        hub, hub_t = Q[:, i], V[:, i]      # copies (i is an index array): kept when V's hub rows are zeroed
    massless = HK.of(model.scenario.hub).massless
    if massless:          # its body's mass only conditions the matrix (assembly.assemble): not counted
        V[:, i] = 0.0     # (V is this function's own array: from here only the energy and momenta read these rows)
    MV = (M @ V.T).T   # M symmetric: rows of V M
    series = {"hub_x": hub[:, 0], "hub_y": hub[:, 1], "hub_angle": hub[:, 2],
              "kinetic_energy": 0.5 * np.einsum("ij,ij->i", MV, V)}
    # momenta u' M v for the rigid motions u: translation along x, y and rotation about the origin
    P_x, P_y, H = np.zeros(N), np.zeros(N), np.zeros(N)
    if model.hub_node is not None and not massless:
        P_x, P_y = MV[:, i[0]].copy(), MV[:, i[1]].copy()
        H = -hub[:, 1] * MV[:, i[0]] + hub[:, 0] * MV[:, i[1]] + MV[:, i[2]]
    strain, spring = np.zeros(N), np.zeros(N)
    c, s_ = np.cos(hub[:, 2]), np.sin(hub[:, 2])
    for b in model.booms:
        k = b.index
        X = _boom_nodes(b, Q)
        idx = np.array(b.ltg)
        B = MV[:, idx]                                    # samples x nodes x (x, y, slope_x, slope_y)
        P_x += B[..., 0].sum(axis=1)
        P_y += B[..., 1].sum(axis=1)
        H += (-X[..., 1] * B[..., 0] + X[..., 0] * B[..., 1] - X[..., 3] * B[..., 2] + X[..., 2] * B[..., 3]).sum(axis=1)
        slope = (X[:, 0, 2], X[:, 0, 3])
        d = G.turned(b.direction, hub[:, 2])     # the start direction carried by the hub
        # followed continuously, as the run does (lockup.RootAngles): atan2 wraps at pi, the boom does not
        theta = np.unwrap(G.root_angle(slope, d, b.sense))
        series[f"theta[{k}]"] = theta
        series[f"theta_dot[{k}]"] = G.root_rate(slope, (V[:, idx[0, 2]], V[:, idx[0, 3]]), hub_t[:, 2], b.sense)
        series[f"w[{k}]"] = G.tip_deflection(X[:, 0, :2].T, X[:, -1, :2].T, G.root_tangent(d, theta, b.sense), b.sense)
        tx, ty = X[:, -1, 0] - hub[:, 0], X[:, -1, 1] - hub[:, 1]
        series[f"tip_x_hub[{k}]"], series[f"tip_y_hub[{k}]"] = c * tx + s_ * ty, -s_ * tx + c * ty
        series[f"M_root[{k}]"] = -b.sense * b.boom.EI * G.root_curvature(X[:, 0], X[:, 1], b.boom.length / b.boom.n_el)
        series[f"M_latch[{k}]"] = np.full(N, math.nan)
        strain += strain_energy(b, X) + pin_energy(model, b, X, hub)
        locked = stage >= locked_at.get(k, np.inf)
        spring += spring_energy(b, theta, locked)
    series["strain_energy"], series["spring_energy"] = strain, spring
    series["P_x"], series["P_y"], series["H"] = P_x, P_y, H
    return t, stage, series


def _latch_moments(model: A.Model, run: Run, t: np.ndarray, stage: np.ndarray, series: dict) -> None:
    """M_latch (assembly.latch_moment: M_root's sign, to which it converges with the mesh) from
    the latch sensors of the stages in which each boom is locked."""
    for k, st in enumerate(run.stages):
        for b in model.booms:
            torque = st.booms[b.index].lock
            if b.index not in st.locked or torque is None:
                continue
            rows = np.flatnonzero(stage == k)
            n = min(len(rows), len(torque))
            series[f"M_latch[{b.index}]"][rows[:n]] = A.latch_moment(b, torque[:n, -1])


def shapes(model: A.Model, states: list, at) -> tuple:
    """Node positions of every boom at the steps nearest to the instants ``at`` that the run
    reached (up to half a step beyond its last)."""
    t = np.array([s.t for s in states])
    out = []
    dt = model.scenario.dt
    for when in at:
        if when > t[-1] + 0.5 * dt:
            continue
        k = int(np.argmin(np.abs(t - when)))
        q = states[k].q
        for b in model.booms:
            X = _boom_nodes(b, q[None])[0]
            out.append(Shape(t=float(t[k]), boom=b.index, x=X[:, 0], y=X[:, 1]))
    return tuple(out)


STEPS_PER_PERIOD = 20
"""Fewest steps per period of a boom's first clamped mode below which a run is warned: at
dt omega = 2 pi / 20 generalized-alpha lengthens that period by ~1 % (its period error is
~ (dt omega)^2 / 12, that of the trapezoidal rule; Hilber, Hughes & Taylor 1977), and a coarser
step smears the vibration after lock-up and the lock-up instant with it."""


def step_warnings(sc: S.Scenario) -> tuple[Caveat, ...]:
    """A RESOLUTION caveat for each boom whose first clamped period (Boom.clamped_frequency) the
    scenario's step resolves with fewer than STEPS_PER_PERIOD steps."""
    out = []
    for i, b in enumerate(sc.booms):
        period = 2 * math.pi / b.clamped_frequency
        if sc.dt * STEPS_PER_PERIOD > period:
            out.append(Caveat(Concern.RESOLUTION,
                              f"solver.dt = {sc.dt:g} resolves boom {i}{f' ({b.name})' if b.name else ''}'s first "
                              f"clamped period {period:.3g} with "
                              f"{period / sc.dt:.1f} steps, fewer than {STEPS_PER_PERIOD}: its vibration and "
                              f"lock-up time are not converged; use dt <= {period / STEPS_PER_PERIOD:.3g}"))
    return tuple(out)


def check_cost(sc: S.Scenario, allow_expensive: bool = False) -> None:
    """Refuse, before anything is built, a scenario Exudyn cannot count (more than 2^31 - 1 steps)
    or, unless ``allow_expensive``, one beyond budget.COST_LIMIT element-steps (every boom's n_el
    times the steps to end.time, + end.after with an end event: each step's state is kept for the
    outputs, ~64 bytes an element-step, 3 GiB at the limit) or with a dense linearisation beyond
    budget.DENSE_LIMIT (``budget.check_budget``)."""
    steps = math.ceil(sc.end.horizon / sc.dt)
    n_el = sum(b.n_el for b in sc.booms)
    check_budget(steps, steps * n_el, 3 + sum(4 * (b.n_el + 1) for b in sc.booms), allow_expensive,
                   step=f"solver.dt = {sc.dt:g} to t = {sc.end.horizon:g}",
                   run=f"{steps:.3g} steps of {n_el} elements (every boom's n_el), each step's state kept")


STIFF_STEP_LIMIT = 2e9
"""The largest (omega_max dt)^2 of a generalized-alpha run, omega_max the highest frequency of a
boom (``stiffest_mode``).  Newton's iteration matrix is K + M / (beta dt^2) and its tolerance is
relative to a residual that the stiff modes dominate, so at a large (omega_max dt)^2 the slow
motion (the deployment itself) drowns in the stiff one.  Measured on a pinned boom under a
constant torque (n_el 4, dt 0.01, EI raised, EA = 1e5 EI / L^2): theta at t = 0.5 is the rigid
pendulum's to 4 digits at (omega_max dt)^2 = 1.5e9, 0.6 % off at 1.5e10, 20 % off at 1.5e11,
of the wrong sign at 1.5e14; at mass_per_length = 1e-300 Exudyn's factorisation failed ("matrix
is not factorized")."""


def stiffest_mode(b: S.Boom) -> tuple[float, str]:
    """(omega_max^2, the parameter that makes it) of boom b: an upper bound, the sum of the
    highest element frequencies of Exudyn's cable, omega^2 = 92 EA / (rho h^2) axial and
    3600 EI / (rho h^4) bending, and of the root's springs (drive springs, stops, a spring
    latch: 405 k / (rho h^3), the root slope's mass ~ rho h^3); h = L / n_el, rho the mass per
    length.  The constants are the largest eigenvalue of M^-1 K from Exudyn's linearisation over
    each term alone (n_el 4 and 8, to 0.1 %)."""
    h, rho = b.length / b.n_el, b.mass_per_length
    k = sum(d.stiffness for d in b.drives if isinstance(d, (S.SpringDrive, S.StopDrive))) + \
        LK.of(b.latch).stiffness(b.latch)
    terms = {"EA": 92.0 * A.axial_stiffness(b) / (rho * h**2), "EI": 3600.0 * b.EI / (rho * h**4),
             "its root springs' stiffness": 405.0 * k / (rho * h**3)}
    return sum(terms.values()), max(terms, key=terms.get)


def check_representable(sc: S.Scenario) -> None:
    """Refuse what the parameters' ranges (scenario.MAGNITUDE) leave to combinations: a boom's
    EA (its own, or the default from EI / L^2) outside that range, a free hub's inertia lost in
    round-off next to the booms' (HUB_INERTIA_MIN), and a generalized-alpha step too long for a
    boom's stiffest mode (STIFF_STEP_LIMIT)."""
    HK.of(sc.hub).check(sc.hub, sc)
    for i, b in enumerate(sc.booms):
        EA = A.axial_stiffness(b)
        if not 1 / S.MAGNITUDE <= EA <= S.MAGNITUDE:
            raise S.ScenarioError(f"boom[{i}].EA = {EA:g} (default {A.DEFAULT_AXIAL_FACTOR:g} EI / length^2 when not "
                                  f"given) must be within {1 / S.MAGNITUDE:g} .. {S.MAGNITUDE:g}")
        if sc.solver.explicit:    # velocity Verlet has no Newton; its own step limit is checked at the start
            continue
        omega2, what = stiffest_mode(b)
        if omega2 * sc.dt**2 > STIFF_STEP_LIMIT:
            raise S.ScenarioError(
                f"solver.dt = {sc.dt:g} is too long for boom[{i}]'s stiffest mode (omega ~ {math.sqrt(omega2):.3g} from "
                f"{what}, mass_per_length = {b.mass_per_length:g}, n_el = {b.n_el}): (omega dt)^2 = "
                f"{omega2 * sc.dt**2:.3g} > {STIFF_STEP_LIMIT:g}, where Newton loses the boom's slow motion to the "
                f"stiff one; use solver.dt <= {math.sqrt(STIFF_STEP_LIMIT / omega2):.3g}")


def check_request(sc: S.Scenario, shapes_at=(), allow_expensive: bool = False) -> tuple[float, ...]:
    """What ``simulate_scenario`` checks before it builds anything: the instants ``shapes_at``
    (one or several, in [0, end.time], or to end.time + end.after with an end event; returned as
    a tuple), the cost (``check_cost``) and what the scenario's ranges leave to combinations
    (``check_representable``)."""
    at = tuple(real("shapes_at", x) for x in np.atleast_1d(np.asarray(shapes_at, dtype=object)))
    late = [x for x in at if not 0 <= x <= sc.end.horizon]
    if late:
        what = "end.time + end.after" if sc.end.event else "end.time"
        raise ParameterError(f"shapes_at must be in [0, {what} = {sc.end.horizon!r}], got {late[0]!r}")
    check_cost(sc, allow_expensive)
    check_representable(sc)
    return at


def simulate_scenario(sc: S.Scenario, *, shapes_at=(), wall_limit: float = WALL_LIMIT,
                      on_step=None, allow_expensive: bool = False) -> ScenarioResult:
    """Run scenario ``sc`` (its solver settings and end) and return its outputs; a breakdown is
    Status.FAILED with its Failure and what was computed before it, a scenario with an end
    event that never came is NO_LOCKUP.  A failing drive law is bad input: ParameterError.
    shapes_at: instants (one or several, ``check_request``) of the boom shapes, each at the
    nearest step the run reached (none beyond the end of a run that stopped early).
    on_step: the user's post-step function ``on_step(mbs, t)``, called after every step the run
    keeps; False ends the run there (``stages.run_stages``).  allow_expensive: run beyond the cost
    guard (``check_cost``)."""
    if not isinstance(sc, S.Scenario):
        raise ParameterError(f"scenario must be a boomdeploy.scenario.Scenario, got {sc!r}")
    positive("wall_limit", wall_limit)
    at = check_request(sc, shapes_at, allow_expensive)
    start = time.perf_counter()
    with S.law_time_limit(sc.solver.law_time_limit):   # every law evaluation of the run, linearisations too
        model = A.assemble(sc)
        states = []
        failure, reason = None, ""
        try:
            run = run_stages(model, deadline=start + wall_limit, states=states, on_step=on_step)
        except StagedRunFailure as err:
            run, failure, reason = err.partial, err.failure, err.reason
        locked_at = {b.index: 0 for b in model.booms if b.boom.clamped}
        for x in run.lockups:
            locked_at[x.boom] = next(k for k, st in enumerate(run.stages) if x.boom in st.locked) \
                if any(x.boom in st.locked for st in run.stages) else len(run.stages)
        t, stage, series = histories(model, states, locked_at)
    _latch_moments(model, run, t, stage, series)
    if failure is not None:
        status = Status.FAILED
    elif run.ended is EndReason.NO_LOCKUP:
        status, reason = Status.NO_LOCKUP, f"the end event {sc.end.event!r} did not come by t = {sc.end.time:g}"
    else:
        clamped, free = sum(b.clamped for b in sc.booms), sum(b.free for b in sc.booms)
        all_locked = clamped + free + len(run.lockups) == len(sc.booms)
        status = Status.LOCKED if all_locked else Status.NO_LOCKUP
        end = f"at t = {t[-1]:g} (stopped by on_step)" if run.ended is EndReason.STOPPED else f"at t = {sc.end.time:g}"
        reason = (f"{len(run.lockups)} lock-up(s)" + (f", first at t = {run.lockups[0].time:.12g}" if run.lockups else "")
                  + (f", {clamped} boom(s) clamped from the start" if clamped else "")
                  + (f", {free} boom(s) without a lock (lock angle pi)" if free else "")
                  + ("" if all_locked else f"; {len(sc.booms) - clamped - free - len(run.lockups)} boom(s) still deploying "
                     f"{end}") + ("; stopped by on_step" if run.ended is EndReason.STOPPED and all_locked else ""))
    info = {**run.info, "wall_time_s": time.perf_counter() - start, "n_ode2": model.mbs.systemData.ODE2Size(),
            "dt": sc.dt}
    return ScenarioResult(scenario=sc, status=status, reason=reason, t=t, stage=stage, series=series,
                          lockups=run.lockups, shapes=shapes(model, states, at), failure=failure, info=info,
                          warnings=step_warnings(sc))
