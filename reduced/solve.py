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

from ..case import Case, ParameterError, positive
from ..result import Deployment, Failure, Histories, RunFailure, Status, check_lock_rate
from ._generated import LEVELS, PRINTED, SYSTEM_ID, SYSTEMS
from .integrate import (BLOW_UP, LOCKED, NO_LOCKUP, NOT_FINITE, STEP_UNDERFLOW, TOO_MANY_STEPS,
                        deploy_compiled, dense)

# LEVELS: the memo's levels, linear (f = 0), f1..f4 (eqs 4a-4d, A7-A10), rigid (eq 7); PRINTED: its
# equations as printed where they differ from the derivation (docs/errata.md); both as generated.


@dataclass(frozen=True)
class Tolerances:
    """Integration settings. ``w_max``: |w/L| beyond this is a blow-up (status failed);
    ``tau_max``: no lock-up by then is status no-lockup; ``dtau_out``: spacing of the histories;
    ``max_steps``: a guard against a run that never ends (status failed)."""

    rtol: float = 1e-10
    atol: float = 1e-12
    tau_max: float = 100.0
    w_max: float = 1e3
    dtau_out: float = 2e-3
    max_steps: int = 2_000_000

    def __post_init__(self):
        for name in ("rtol", "atol", "tau_max", "w_max", "dtau_out", "max_steps"):
            positive(name, getattr(self, name))


def check_level(level: str) -> str:
    if level not in LEVELS + PRINTED:
        raise ParameterError(f"model must be one of {', '.join(LEVELS + PRINTED)}; got {level!r}")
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
    BLOW_UP: "|w/L| exceeded {w_max:g} at tau = {t:.6g} before lock-up (unbounded growth)",
    STEP_UNDERFLOW: "the solver broke down at tau = {t:.6g} with w/L = {w:.3g}, theta' = {td:.3g} "
                    "(step size underflow: finite-time blow-up)",
    TOO_MANY_STEPS: "the solver took more than max_steps = {max_steps} steps (stopped at tau = {t:.6g})",
    NOT_FINITE: "the solution became non-finite at tau = {t:.6g}",
}


def deploy(case: Case, level: str = "f4", tol: Tolerances = Tolerances()) -> Deployment:
    """Deployment from rest to lock-up for one level of the memo's equations."""
    sid = SYSTEM_ID[(check_level(level), case.fixed_hub)]
    p = np.array([case.k, case.zeta, case.m_T, 0.0 if case.fixed_hub else case.m_R])
    try:
        status, ts, ys, Fs, n_rhs = deploy_compiled(sid, p, tol.rtol, tol.atol, tol.tau_max, tol.w_max,
                                                    tol.max_steps)
    except ZeroDivisionError:
        return Deployment(case, level, Status.FAILED, "the mass matrix became singular (a zero pivot)",
                          failure=Failure.SINGULAR)
    t, y = float(ts[-1]), ys[-1]
    hist = _histories(ts, ys, Fs, tol.dtau_out)
    if status != LOCKED:
        reason = _REASON[status].format(t=t, w=y[2], td=y[3], **dataclasses.asdict(tol))
        if status == NO_LOCKUP:
            return Deployment(case, level, Status.NO_LOCKUP, reason, histories=hist)
        failure = Failure.SOLVER if status == TOO_MANY_STEPS else Failure.BLOW_UP
        return Deployment(case, level, Status.FAILED, reason, histories=hist, failure=failure)
    try:
        check_lock_rate(float(y[3]), 1e3 * tol.atol)
    except RunFailure as err:
        return Deployment(case, level, Status.FAILED, err.reason, histories=hist, failure=err.failure)
    return Deployment(case, level, Status.LOCKED, "theta reached pi/2", tau_D=t, w_lock=float(y[2]),
                      theta_dot_lock=float(y[3]), v_lock=float(y[1]), histories=hist,
                      info={"state_lock": [float(x) for x in y], "rtol": tol.rtol, "atol": tol.atol,
                            "n_steps": int(len(ts) - 1), "n_rhs": int(n_rhs)})


def _histories(ts, ys, Fs, dtau):
    """The histories on a uniform tau grid to the last point, from the integrator's 7th-order
    continuous extension (as accurate as the steps themselves)."""
    n = max(2, int(math.ceil(ts[-1] / dtau)) + 1)
    tau = np.linspace(0.0, ts[-1], n)
    y = dense(ts, ys, Fs, tau)
    return Histories(tau=tau, theta=y[0], v=y[1], w=y[2])
