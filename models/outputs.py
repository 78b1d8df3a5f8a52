"""Outputs of a scenario's run, kept over every stage (deployment, each lock-up, post-lock), and
the entry point ``simulate_scenario`` that runs a Scenario and decides its status once.

Histories (one value per step, every stage; names with the boom's index in brackets):

- ``theta[i]``, ``theta_dot[i]``: root angle of boom i relative to the hub and its rate;
- ``w[i]``: tip deflection in the root frame (the memo's w: (r_tip - r_root) . e2, positive when
  the tip lags the root's rotation); ``tip_x_hub[i]``, ``tip_y_hub[i]``: the tip relative to the
  hub's reference point, in the hub frame;
- ``M_root[i]``: root bending moment EI kappa(0) in the theta sense (memo's M_R = EI W_ss(0));
  ``M_latch[i]``: the same moment the second way, minus the latch's reaction torque (nan before
  the boom locks and for NoLatch);
- ``hub_x``, ``hub_y``, ``hub_angle``;
- ``kinetic_energy``, ``P_x``, ``P_y`` (linear momentum), ``H`` (angular momentum about the
  origin): u^T M v with u the whole system's rigid motions (M is constant for these elements);
  ``strain_energy`` of the booms (bending EI kappa^2/2 and axial EA eps^2/2 over the cubic
  Hermite centre line, Gauss quadrature) and ``spring_energy`` of the active drive springs and
  spring latches (torque drives and laws have no potential: their work is the user's to add).

Shapes: node positions of every boom at requested instants (the nearest step).
Nondimensional values divide by the scenario's Scales (time, length, moment; energy as moment).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from boomdeploy import scenario as S
from boomdeploy.case import ParameterError
from boomdeploy.result import Failure, RunFailure, Status

from . import assembly as A
from . import run as R

KINDS = {"theta": None, "theta_dot": "rate", "w": "length", "tip_x_hub": "length", "tip_y_hub": "length",
         "M_root": "moment", "M_latch": "moment", "hub_x": "length", "hub_y": "length", "hub_angle": None,
         "kinetic_energy": "moment", "strain_energy": "moment", "spring_energy": "moment", "P_x": "linear_momentum", "P_y": "linear_momentum", "H": "angular_momentum"}
"""Every output's base name and the kind of scale that makes it nondimensional."""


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

    scenario: S.Scenario
    status: Status
    reason: str
    t: np.ndarray
    stage: np.ndarray
    series: dict
    lockups: tuple = ()
    shapes: tuple = ()
    failure: Failure | None = None
    info: dict = field(default_factory=dict)

    def scale(self, name: str) -> float:
        sc = self.scenario.scales
        kind = KINDS[name.split("[")[0]]
        return {None: 1.0, "rate": 1.0 / sc.time, "length": sc.length, "moment": sc.moment,
                "linear_momentum": sc.moment * sc.time / sc.length, "angular_momentum": sc.moment * sc.time}[kind]

    def columns(self, nondimensional: bool = False) -> dict:
        """{"t": ..., "stage": ..., name: ...} as arrays (nondimensional: over the Scales)."""
        k = self.scenario.scales.time if nondimensional else 1.0
        out = {"t": self.t / k, "stage": self.stage}
        out.update({n: v / (self.scale(n) if nondimensional else 1.0) for n, v in self.series.items()})
        return out

    def to_frame(self, nondimensional: bool = False):
        """The histories as a pandas DataFrame (pandas is optional: ``columns()`` needs none)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("to_frame() needs pandas (pip install pandas); columns() gives the same "
                              "arrays without it") from None
        return pd.DataFrame(self.columns(nondimensional))

    def summary(self, nondimensional: bool = False) -> dict:
        """Per output its min, max, the times of both and its final value; the lock-ups; status."""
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
        return {"scenario": self.scenario.name, "status": self.status.value, "reason": self.reason,
                "failure": None if self.failure is None else self.failure.value,
                "lockups": [{"boom": x.boom, "t": float(x.time / k), "theta_dot": float(x.theta_dot * k),
                             "w": float(x.w / (self.scenario.scales.length if nondimensional else 1.0))}
                            for x in self.lockups],
                "outputs": out, "info": {k_: v for k_, v in self.info.items() if not isinstance(v, list)}}


def _rigid_modes(model: A.Model, q) -> tuple:
    """ux, uy, ur (rotation about the origin) of the whole system at configuration q."""
    n = len(q)
    ux, uy, ur = np.zeros(n), np.zeros(n), np.zeros(n)
    if model.hub_node is not None:
        i = model.node_indices(model.hub_node)
        ux[i[0]], uy[i[1]], ur[i] = 1.0, 1.0, [-q[i[1]], q[i[0]], 1.0]
    for b in model.booms:
        for node, ref in zip(b.nodes, b.refs):
            j = model.node_indices(node)
            x = np.asarray(ref) + q[j]
            ux[j[0]], uy[j[1]], ur[j] = 1.0, 1.0, [-x[1], x[0], -x[3], x[2]]
    return ux, uy, ur


def histories(model: A.Model, states: list, locked_at: dict) -> tuple:
    """(t, stage, series) from the run's states; ``locked_at``: boom -> stage from which it is locked."""
    ss = R.settings(1.0, 0.0, 1.0, 0.8)
    M = np.asarray(model.mbs.ComputeLinearizedSystem(ss)[0])
    t = np.array([s[1] for s in states])
    stage = np.array([s[0] for s in states])
    series = {n: np.empty(len(states)) for n in ("hub_x", "hub_y", "hub_angle", "kinetic_energy", "strain_energy",
                                                   "spring_energy", "P_x", "P_y", "H")}
    for b in model.booms:
        for n in ("theta", "theta_dot", "w", "tip_x_hub", "tip_y_hub", "M_root", "M_latch"):
            series[f"{n}[{b.index}]"] = np.empty(len(states))
    for k, (st, _, q, v) in enumerate(states):
        hub, _ = model.hub_pose(q, v)
        series["hub_x"][k], series["hub_y"][k], series["hub_angle"][k] = hub
        series["kinetic_energy"][k] = 0.5 * v @ M @ v
        series["P_x"][k], series["P_y"][k], series["H"][k] = (u @ M @ v for u in _rigid_modes(model, q))
        c, s_ = math.cos(hub[2]), math.sin(hub[2])
        series["strain_energy"][k] = sum(strain_energy(model, b, q) for b in model.booms)
        series["spring_energy"][k] = sum(spring_energy(b, model.root_angle(b, q, v)[0], b.index in locked_at
                                                       and st >= locked_at[b.index]) for b in model.booms)
        for b in model.booms:
            i = b.index
            theta, theta_dot = model.root_angle(b, q, v)
            series[f"theta[{i}]"][k], series[f"theta_dot[{i}]"][k] = theta, theta_dot
            series[f"w[{i}]"][k] = model.tip_deflection(b, q, theta)
            it = model.node_indices(b.nodes[-1])
            dx, dy = b.refs[-1][0] + q[it[0]] - hub[0], b.refs[-1][1] + q[it[1]] - hub[1]
            series[f"tip_x_hub[{i}]"][k], series[f"tip_y_hub[{i}]"][k] = c * dx + s_ * dy, -s_ * dx + c * dy
            series[f"M_root[{i}]"][k] = _root_moment(model, b, q)
            series[f"M_latch[{i}]"][k] = math.nan
    return t, stage, series


_GAUSS = np.polynomial.legendre.leggauss(5)


def strain_energy(model: A.Model, b: A.BoomItems, q) -> float:
    """Elastic energy of boom b: sum over elements of the integral of EI kappa^2/2 + EA eps^2/2,
    with the centre line r(xi) the cubic Hermite interpolation of the nodes' positions and slopes
    (the ANCF cable's own), kappa = r' x r'' / |r'|^3, eps = |r'| - 1."""
    X = np.array([np.asarray(ref) + q[model.node_indices(n)] for n, ref in zip(b.nodes, b.refs)])
    h = b.boom.length / b.boom.n_el
    xi, wts = (_GAUSS[0] + 1) / 2, _GAUSS[1] / 2
    d1 = np.array([6 * xi**2 - 6 * xi, 1 - 4 * xi + 3 * xi**2, -6 * xi**2 + 6 * xi, -2 * xi + 3 * xi**2]) / h
    d2 = np.array([12 * xi - 6, -4 + 6 * xi, -12 * xi + 6, -2 + 6 * xi]) / h**2
    EA, EI = A.axial_stiffness(b.boom), b.boom.EI
    U = 0.0
    for e in range(b.boom.n_el):
        P = np.array([X[e, :2], h * X[e, 2:], X[e + 1, :2], h * X[e + 1, 2:]])   # 4 x 2
        r1, r2 = d1.T @ P, d2.T @ P
        n1 = np.hypot(r1[:, 0], r1[:, 1])
        kappa = (r1[:, 0] * r2[:, 1] - r1[:, 1] * r2[:, 0]) / n1**3
        U += h * float(wts @ (0.5 * EI * kappa**2 + 0.5 * EA * (n1 - 1) ** 2))
    return U


def spring_energy(b: A.BoomItems, theta: float, locked: bool) -> float:
    """Energy of boom b's active root spring: the drive spring before lock-up (or with NoLatch),
    the spring latch after it."""
    drive, latch = b.boom.drive, b.boom.latch
    if locked and isinstance(latch, S.SpringLatch):
        return 0.5 * latch.stiffness * (theta - b.boom.lock_angle) ** 2
    if isinstance(drive, S.SpringDrive) and (not locked or isinstance(latch, S.NoLatch)):
        neutral = b.boom.lock_angle if drive.neutral is None else drive.neutral
        return 0.5 * drive.stiffness * (neutral - theta) ** 2
    return 0.0


def _root_moment(model: A.Model, b: A.BoomItems, q) -> float:
    """EI kappa at the root of boom b's first element, in the theta sense."""
    import exudyn as exu
    model.mbs.systemData.SetODE2Coordinates(list(q), configuration=exu.ConfigurationType.Visualization)
    kappa = model.mbs.GetObjectOutputBody(b.elements[0], exu.OutputVariableType.CurvatureLocal, [0.0, 0.0, 0.0],
                                          configuration=exu.ConfigurationType.Visualization)
    return -b.sense * b.boom.EI * float(kappa[0] if np.ndim(kappa) else kappa)


def _latch_moments(model: A.Model, run: R.Run, t: np.ndarray, stage: np.ndarray, series: dict) -> None:
    """M_latch from the latch sensors of the stages in which each boom is locked."""
    for k, st in enumerate(run.stages):
        for b in model.booms:
            if b.index not in st.locked or f"{b.index}.lock" not in st.data:
                continue
            torque = st.data[f"{b.index}.lock"]
            rows = np.flatnonzero(stage == k)
            n = min(len(rows), len(torque))
            series[f"M_latch[{b.index}]"][rows[:n]] = b.sense * torque[:n, -1]


def shapes(model: A.Model, states: list, at) -> tuple:
    """Node positions of every boom at the steps nearest to the instants ``at``."""
    t = np.array([s[1] for s in states])
    out = []
    for when in at:
        k = int(np.argmin(np.abs(t - when)))
        q = states[k][2]
        for b in model.booms:
            idx = np.array([model.node_indices(n)[:2] for n in b.nodes])
            ref = np.array(b.refs)[:, :2]
            pos = ref + q[idx]
            out.append(Shape(t=float(t[k]), boom=b.index, x=pos[:, 0], y=pos[:, 1]))
    return tuple(out)


def simulate_scenario(sc: S.Scenario, *, shapes_at=(), wall_limit: float = R.WALL_LIMIT) -> ScenarioResult:
    """Run scenario ``sc`` (its solver settings and end) and return its outputs; a breakdown is
    Status.FAILED with its Failure and what was computed before it, a scenario with an end
    event that never came is NO_LOCKUP.  A failing drive law is bad input: ParameterError."""
    if not isinstance(sc, S.Scenario):
        raise ParameterError(f"scenario must be a boomdeploy.scenario.Scenario, got {sc!r}")
    R.positive("wall_limit", wall_limit)
    at = tuple(R.real("shapes_at", x) for x in shapes_at)
    start = time.perf_counter()
    model = A.assemble(sc)
    states = []
    failure, reason = None, ""
    try:
        run = R.run_stages(model, deadline=start + wall_limit, states=states)
    except RunFailure as err:
        run, failure, reason = err.partial, err.failure, err.reason
    locked_at = {b.index: 0 for b in model.booms if b.boom.clamped}
    for x in run.lockups:
        locked_at[x.boom] = next(k for k, st in enumerate(run.stages) if x.boom in st.locked) \
            if any(x.boom in st.locked for st in run.stages) else len(run.stages)
    t, stage, series = histories(model, states, locked_at)
    _latch_moments(model, run, t, stage, series)
    if failure is not None:
        status = Status.FAILED
    elif run.ended == "no-lockup":
        status, reason = Status.NO_LOCKUP, f"the end event {sc.end.event!r} did not come by t = {sc.end.time:g}"
    else:
        clamped = sum(b.clamped for b in sc.booms)
        all_locked = clamped + len(run.lockups) == len(sc.booms)
        status = Status.LOCKED if all_locked else Status.NO_LOCKUP
        reason = (f"{len(run.lockups)} lock-up(s)" + (f", first at t = {run.lockups[0].time:.12g}" if run.lockups else "")
                  + (f", {clamped} boom(s) clamped from the start" if clamped else "")
                  + ("" if all_locked else f"; {len(sc.booms) - clamped - len(run.lockups)} boom(s) still deploying "
                     f"at t = {sc.end.time:g}"))
    info = {**run.info, "wall_time_s": time.perf_counter() - start, "n_ode2": model.mbs.systemData.ODE2Size(),
            "dt": sc.dt}
    return ScenarioResult(scenario=sc, status=status, reason=reason, t=t, stage=stage, series=series,
                          lockups=run.lockups, shapes=shapes(model, states, at), failure=failure, info=info)
