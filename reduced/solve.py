"""Numerical deployment solves of the memo's reduced equations (eq 3 with f_j, eq 7, eq 9).

Every level is integrated from rest (theta = v = w = 0, eq 3) until the lock-up event
theta = pi/2, with the compiled DOP853 of reduced/integrate.py, which locates the event to
round-off.  The right-hand sides are the generated ones (reduced/_generated.py, from
reduced/derivation.py).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..case import Case, ParameterError, check_tau_max, positive
from ..result import (Caveat, Concern, Deployment, Failure, Histories, RunFailure, Status, check_lock_rate,
                      fragile_passage)
from ._generated import SYSTEM_ID, SYSTEMS
from .levels import DERIVED, PRINTED, REGISTRY
from .integrate import (BLOW_UP, LOCKED, NO_LOCKUP, NOT_FINITE, STEP_UNDERFLOW, TOO_MANY_STEPS,
                        deploy_compiled, dense)

# DERIVED: the memo's levels, linear (f = 0), f1..f4 (eqs 4a-4d, A7-A10), rigid (eq 7); PRINTED: its
# equations as printed where they differ from the derivation (docs/errata.md); both as generated
# (reduced/levels.py describes each).


@dataclass(frozen=True)
class Tolerances:
    """Integration settings. ``w_max``: |w/L| beyond this is a blow-up (status failed);
    ``tau_max``: no lock-up by then is status no-lockup (None: the case's rule,
    ``Case.tau_limit(TAU_LIMIT_FLOOR)``); ``dtau_out``: spacing of the histories;
    ``max_steps``: a guard against a run that never ends (status failed)."""

    rtol: float = 1e-10
    atol: float = 1e-12
    tau_max: float | None = None
    w_max: float = 1e3
    dtau_out: float = 2e-3
    max_steps: int = 2_000_000

    def __post_init__(self):
        for name in ("rtol", "atol", "w_max", "dtau_out", "max_steps"):
            positive(name, getattr(self, name))
        if self.tau_max is not None:
            check_tau_max("tau_max", self.tau_max)

    def limit(self, case: Case) -> float:
        return case.tau_limit(TAU_LIMIT_FLOOR) if self.tau_max is None else self.tau_max


TAU_LIMIT_FLOOR = 100.0
"""tau: the reduced levels' no-lock-up limit is at least this (f2 past its threshold locks late,
memo fig 5b; a reduced solve to tau = 100 costs milliseconds)."""

MOMENTUM_DRIFT = 1e-3
"""|P_y| / I_theta_v above which a level that keeps no y-momentum gets a warning: its hub is
drifting (the consistent levels keep |P_y| < 1e-9, tests/test_reduced.py)."""
_NO_MOMENTUM = tuple(lv.name for lv in REGISTRY                # free-hub levels whose v row is no
                     if lv.equations == "derived" and not lv.momentum)   # momentum balance


def y_momentum(case: Case, y) -> float:
    """Total y-momentum of half hub, boom and tip over (mbar_B L omega_p H_1), levels with U = 0:
    I_vv v' - I_tv sin(theta) theta' + I_vw (w' sin(theta) + w theta' cos(theta)), from
    eta = v + s cos(theta) + W sin(theta) (eq A5) integrated over the boom, the tip and the hub
    (equal to ``derivation.y_momentum("f2")``, tests/test_reduced.py)."""
    theta, v, w, td, vd, wd = y
    H1 = case.H1
    return ((1 + case.m_T + case.m_R) * vd - (0.5 + case.m_T) * math.sin(theta) * td
            + (0.375 + case.m_T) * (wd * math.sin(theta) + w * td * math.cos(theta))) / H1


def _momentum_warning(case: Case, level: str, t: float, y) -> tuple[Caveat, ...]:
    if case.fixed_hub or level not in _NO_MOMENTUM:
        return ()
    I_tv = (0.5 + case.m_T) / case.H1
    P = y_momentum(case, y)
    if abs(P) <= MOMENTUM_DRIFT * I_tv:
        return ()
    return (Caveat(Concern.CONSERVATION,
                   f"the {level} equations with a free hub keep no y-momentum: |P_y| = {abs(P):.3g} (over "
                   f"mbar_B L omega_p H_1) at tau = {t:.4g}, from 0 at rest, and the hub is at v/L = {y[1]:.3g}; "
                   "its v row is no momentum balance (the linear level drops the centripetal "
                   "-I_tv theta'^2 cos(theta); eq 7 as printed too, errata E4); the consistent levels "
                   "(f1..f4, rigid) keep it", tau=t, margin=abs(P)),)


def check_level(level: str) -> str:
    """A level whose equations are generated (the derived ones and the printed variants)."""
    if level not in DERIVED + PRINTED:
        raise ParameterError(f"model must be one of {', '.join(DERIVED + PRINTED)}; got {level!r}")
    return level


def rhs(level: str, case: Case):
    """The plain Python y' = f(tau, y), y = (theta, v/L, w/L, theta', v', w'), for reference
    integrations (tests, bench); ``deploy`` runs the compiled integrator instead."""
    system = SYSTEMS[(check_level(level), case.fixed_hub)].py_func
    p = (case.k, case.zeta, case.m_T, 0.0 if case.fixed_hub else case.m_R)

    def f(tau, y):
        e = system(y, *p)
        acc = np.linalg.solve(np.reshape(e[:9], (3, 3)), e[9:])
        return [y[3], y[4], y[5], acc[0], acc[1], acc[2]]

    return f


_REASON = {
    NO_LOCKUP: "theta stayed below pi/2 up to tau_max = {tau_max:g}",
    BLOW_UP: "a deflection coordinate (|w/L| or a mode amplitude) exceeded {w_max:g} at tau = {t:.6g} "
             "before lock-up (unbounded growth)",
    STEP_UNDERFLOW: "the solver broke down at tau = {t:.6g} with w/L = {w:.3g}, theta' = {td:.3g} "
                    "(step size underflow: finite-time blow-up)",
    TOO_MANY_STEPS: "the solver took more than max_steps = {max_steps} steps (stopped at tau = {t:.6g})",
    NOT_FINITE: "the solution became non-finite at tau = {t:.6g}",
}


@dataclass(frozen=True)
class Phase:
    """A reduced level's deployment and its whole state at lock-up (positions, then rates: the
    start of the post-lock-up phase); ``state`` is None unless the result is locked."""

    result: Deployment
    state: np.ndarray | None = None


def deploy(case: Case, level: str = "f4", tol: Tolerances = Tolerances()) -> Deployment:
    """Deployment from rest to lock-up for one level of the memo's equations."""
    return deploy_phase(case, level, tol).result


def deploy_phase(case: Case, level: str = "f4", tol: Tolerances = Tolerances()) -> Phase:
    """``deploy`` with the state at lock-up (theta, v, w, theta', v', w')."""
    sid = SYSTEM_ID[(check_level(level), case.fixed_hub)]
    p = np.array([case.k, case.zeta, case.m_T, 0.0 if case.fixed_hub else case.m_R])
    return integrate_deployment(case, level, sid, p, 6, tol, lambda y: y[:3],
                                warn=lambda t, y: _momentum_warning(case, level, t, y))


def integrate_deployment(case: Case, model: str, sid: int, p: np.ndarray, n: int, tol: Tolerances,
                         observe, info: dict | None = None, warn=None) -> Phase:
    """Run system ``sid`` (parameters p, n states, (theta, v, deflections, rates)) from rest to
    lock-up and turn the outcome into a Deployment, once for every reduced level.

    ``observe(y)`` maps states (n, ...), or their first half (the positions), to (theta, v/L,
    w/L); ``info`` is the level's own record; ``warn(t, y)`` its caveats at the last state."""
    tau_max = tol.limit(case)
    try:
        status, ts, ys, Fs, n_rhs = deploy_compiled(sid, p, np.zeros(n), 0.0, tol.rtol, tol.atol, tau_max,
                                                    tol.w_max, tol.max_steps)
    except ZeroDivisionError:
        return Phase(Deployment(case, model, Status.FAILED, "the mass matrix became singular (a zero pivot)",
                                failure=Failure.SINGULAR))
    t, y = float(ts[-1]), ys[-1]
    theta, v, w = (float(x) for x in observe(y))
    theta_dot = float(y[n // 2])
    hist = _histories(ts, ys, Fs, tol.dtau_out, observe)
    warnings = warn(t, y) if warn else ()
    info = dict(info or {})
    if status != LOCKED:
        reason = _REASON[status].format(t=t, w=w, td=theta_dot, **{**dataclasses.asdict(tol), "tau_max": tau_max})
        if status == NO_LOCKUP:
            return Phase(Deployment(case, model, Status.NO_LOCKUP, reason, histories=hist, warnings=warnings,
                                    info=info))
        failure = Failure.SOLVER if status == TOO_MANY_STEPS else Failure.BLOW_UP
        return Phase(Deployment(case, model, Status.FAILED, reason, histories=hist, failure=failure,
                                warnings=warnings, info=info))
    try:
        check_lock_rate(theta_dot, 1e3 * tol.atol)
    except RunFailure as err:
        return Phase(Deployment(case, model, Status.FAILED, err.reason, histories=hist, failure=err.failure,
                                info=info))
    fragile = fragile_passage(hist)
    # the state at lock-up is also in the record, which the JSON output shows
    result = Deployment(case, model, Status.LOCKED, "theta reached pi/2", tau_D=t, w_lock=w,
                        theta_dot_lock=theta_dot, v_lock=v, histories=hist,
                        warnings=warnings + ((fragile,) if fragile else ()),
                        info={**info, "state_lock": [float(x) for x in y], "rtol": tol.rtol, "atol": tol.atol,
                              "n_steps": int(len(ts) - 1), "n_rhs": int(n_rhs), "tau_max": tau_max})
    return Phase(result, np.array(y, dtype=float))


def _histories(ts, ys, Fs, dtau, observe):
    """The histories on a uniform tau grid to the last point, from the integrator's 7th-order
    continuous extension (as accurate as the steps themselves)."""
    n = max(2, int(math.ceil(ts[-1] / dtau)) + 1)
    tau = np.linspace(0.0, ts[-1], n)
    half = ys.shape[1] // 2                # the observed quantities are positions: not the rates
    theta, v, w = observe(dense(ts, ys[:, :half], Fs[:, :, :half], tau))
    return Histories(tau=tau, theta=theta, v=v, w=w)
