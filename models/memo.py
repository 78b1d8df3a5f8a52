"""The memo's own case on the staged run: ``simulate`` deploys a built Model of a Case (from the
builder, ``build_model(spec(case, ...))``) from rest, locates lock-up, latches and optionally
vibrates after it, with the memo's outputs of boom A; ``locked_frequency`` is the unit of the
post-lock-up window.  ``accuracy.deploy`` is the public entry point, with error bars.
"""
from __future__ import annotations

import math
import time
from dataclasses import replace

import numpy as np
from scipy.linalg import eigh

from .. import scenario as S
from ..case import Case, ParameterError, check_tau_max, positive, real
from ..result import Deployment, Failure, Histories, PostLock, RunFailure, Status, check_periods, fragile_passage

from . import assembly as A
from . import build as B
from . import latches as LK
from .budget import WALL_LIMIT
from .solver import settings
from .stages import EndReason, Run, Stage, StagedRunFailure, run_stages

def locked_frequency(s: B.Spec) -> float:
    """First natural frequency (per tau) of the locked half model, straight along +x at rest.

    A property of the locked structure alone (the same for the half and the full model), used as
    the unit of the post-lock-up window.  The rigid-body mode of a free hub (the half model's hub
    translates along y) is left out by count, not by a threshold: its computed frequency is
    round-off, sqrt(eps |K|/|M|), which grows with the mesh and the axial stiffness and passed a
    threshold of 1e-3 of the beam scale at n_el = 64 (0.004 at k = 0.1, m_R = 1, where the first
    mode is 8.13), which made the window 2000x too long.
    """
    twin = B.build_model(replace(s, full=False, spring_law=None, latch=S.RigidLatch()))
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


def _histories(model: A.Model, stage: Stage) -> Histories:
    """theta, v/L, w/L of boom A over one stage."""
    b = model.boom
    rec = stage.booms[b.index]
    root, root_t, tip = rec.root, rec.root_t, rec.tip
    n = len(root)
    hub = stage.hub.pose[:, 1:] if stage.hub is not None else np.zeros((n, 3))
    hub_t = stage.hub.rate[:, 1:] if stage.hub is not None else np.zeros((n, 3))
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
    kappa, torque = stage.booms[b.index].curvature, stage.booms[b.index].lock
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

    Fixed steps dtau; only a step whose Newton diverges is halved (at most solver._MAX_HALVINGS times,
    counted in info["reduced_steps"]); a breakdown gives Status.FAILED with its Failure and
    Exudyn's reason; wall_limit [s] bounds deployment plus post-lock-up run (checked once per step).
    on_step: the user's own post-step function, as in ``run_stages`` (False ends the run there).
    """
    start = time.perf_counter()
    s = model.spec
    info = {"n_el": s.n_el, "dtau": dtau, "axial_factor": s.axial_factor, "full": s.full,
            "spectral_radius": spectral_radius, "latch": LK.of(s.latch).describe(s.latch),
            "n_ode2": model.mbs.systemData.ODE2Size()}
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
    except StagedRunFailure as err:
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
        until = f"tau = {hist.tau[-1]:.6g}, where on_step stopped the run" if r.ended is EndReason.STOPPED else \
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
    root = run.stages[0].booms[model.boom.index].root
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
