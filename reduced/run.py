"""The reduced-level engine: deploy one case on one level (``boomdeploy.reduced.deploy``), and with
``post_lock_periods`` the post-lock-up phase after it: eq 14 by modal superposition for the
derived levels, the same N-mode model with the root locked for ``ritz``.
"""
from __future__ import annotations

import dataclasses

from ..case import Case, ParameterError
from ..result import Deployment, Errors, check_window
from . import levels
from .postlock import DEFAULT_N_MODES, LockState, post_lock

_DEFAULT = object()      # n_modes not given: postlock.DEFAULT_N_MODES (None means "to a tolerance")


def default_tolerances(name: str):
    """A level's own integration settings (reduced.Tolerances)."""
    if levels.level(name).equations == "ritz":
        from .ritz import TOLERANCES

        return TOLERANCES
    from .solve import Tolerances

    return Tolerances()


def check_level(name: str) -> str:
    """A level's name, or a ParameterError listing the known ones."""
    return levels.level(name).name


def lock_state(result: Deployment) -> LockState:
    """The post-lock-up initial state (eq 14) of a locked result of a derived level, from the
    state its record keeps (``info["state_lock"]``)."""
    return _lock_state(result, result.info["state_lock"])


def _lock_state(result: Deployment, state) -> LockState:
    """The axial tip displacement is u = -(3/5) w^2 (eq 2) at an inextensible level (f4); the
    other levels keep U = 0."""
    theta, v, w, theta_dot, v_dot, w_dot = (float(x) for x in state)
    u = -0.6 * w * w if levels.level(result.model).inextensible else 0.0
    return LockState(tau_D=result.tau_D, theta_dot=theta_dot, v=v, v_dot=v_dot, w=w, w_dot=w_dot, u=u)


def deploy(case: Case, level: str = "f4", *, post_lock_periods: float | None = None,
           n_modes=_DEFAULT, modes: int | None = None, tol=None) -> Deployment:
    """Deploy ``case`` on one reduced level; with ``post_lock_periods`` also the root moment after
    lock-up over that many periods of the locked boom's first mode.

    Derived levels: the post-lock-up phase is eq 14 by modal superposition with ``n_modes`` modes
    (default postlock.DEFAULT_N_MODES; None: as many as its tolerance needs); ``level="rigid"``
    with post-lock is the memo's "rigid deployment, then flexible" variant (fig 9, dashed).
    ``ritz``: ``modes`` = N (default ritz.default_modes(k)), and the post-lock-up phase is the same
    N-mode model with the root locked.  ``tol``: reduced.Tolerances (default: the level's own)."""
    lv = levels.level(level)
    if post_lock_periods is not None:
        check_window(case, post_lock_periods)    # before the deployment, not after
    if lv.equations == "ritz":
        from . import ritz

        if n_modes is not _DEFAULT:
            raise ParameterError("n_modes sets eq 14's modal series of the derived levels; the ritz level "
                                 "takes modes")
        return ritz.deploy(case, modes, post_lock_periods=post_lock_periods, tol=tol or default_tolerances("ritz"))
    levels.check_modes(lv.name, modes)
    from .solve import deploy_phase

    phase = deploy_phase(case, lv.name, tol or default_tolerances(lv.name))
    result = phase.result
    if post_lock_periods is None or not result.locked:
        return result
    pl = post_lock(case, _lock_state(result, phase.state), n_modes=DEFAULT_N_MODES if n_modes is _DEFAULT else n_modes,
                   periods=post_lock_periods)
    # the deployment's integration error (rtol 1e-10) is far below what is shown; the modal
    # truncation of the peak is the one estimated error
    errors = Errors(M_R_peak=pl.info["M_R_peak_error"],
                    method=f"M_R_peak: modal truncation at N = {pl.info['n_modes']} (reduced/postlock.py)")
    return dataclasses.replace(result, post_lock=pl, errors=errors)
