"""The reduced-level engine: deploy one case on one level of the memo's equations, and with
``post_lock_periods`` the post-lock-up modal solution (eq 14) after it (``boomdeploy.reduced.deploy``).
"""
from __future__ import annotations

import dataclasses

from ..case import Case
from ..result import Deployment, Errors
from ..result import check_periods
from .postlock import DEFAULT_N_MODES, LockState, post_lock
from .solve import Tolerances
from .solve import deploy as _deploy_phase


def lock_state(result: Deployment) -> LockState:
    """The post-lock-up initial state of a locked reduced-level result.

    The axial tip displacement is u = -(3/5) w^2 (eq 2) at the inextensible level f4; the
    other levels keep U = 0."""
    theta, v, w, theta_dot, v_dot, w_dot = result.info["state_lock"]
    u = -0.6 * w * w if result.model.startswith("f4") else 0.0
    return LockState(tau_D=result.tau_D, theta_dot=theta_dot, v=v, v_dot=v_dot, w=w, w_dot=w_dot, u=u)


def deploy(case: Case, level: str = "f4", *, post_lock_periods: float | None = None,
           n_modes: int | None = DEFAULT_N_MODES, tol: Tolerances = Tolerances()) -> Deployment:
    """Deploy ``case`` on one reduced level; with ``post_lock_periods`` also the root moment after
    lock-up over that many periods of the locked boom's first mode (eq 14).  ``level="rigid"``
    with post-lock is the memo's "rigid deployment, then flexible" variant (fig 9, dashed)."""
    if post_lock_periods is not None:
        check_periods("post_lock_periods", post_lock_periods)    # before the deployment, not after
    result = _deploy_phase(case, level, tol)
    if post_lock_periods is None or not result.locked:
        return result
    pl = post_lock(case, lock_state(result), n_modes=n_modes, periods=post_lock_periods)
    # the deployment's integration error (rtol 1e-10) is far below what is shown; the modal
    # truncation of the peak is the one estimated error
    errors = Errors(M_R_peak=pl.info["M_R_peak_error"],
                    method=f"M_R_peak: modal truncation at N = {pl.info['n_modes']} (reduced/postlock.py)")
    return dataclasses.replace(result, post_lock=pl, errors=errors)
