"""The ``ritz`` level: deployment, lock-up, latch and post-lock-up vibration of the N-mode boom.

Equations: reduced/ritz_equations.py (the angle field in N clamped-free modes, exact kinematics;
why, there).  Deployment from rest to theta = pi/2 with the one compiled DOP853 of
reduced/integrate.py, whose in-step crossing search locates lock-up to round-off, as for every
level.  Lock-up: a perfectly plastic latch, as the Exudyn model's (boomdeploy/impact.py):

    x'+ = x' - M^-1 G^T (G M^-1 G^T)^-1 G x',      G = e_theta (the root's relative rotation)

so theta' = 0 afterwards and the momentum u^T M x' of every motion u the lock allows (G u = 0:
the hub's translation, the modes) is kept.  Post-lock-up: the *same* N-mode model with theta held
at pi/2 (modes consistent with the deployment's, nonlinear terms kept), integrated over the
window; M_R(tau) = -phi_s(0, tau) over EI/L and its peak.  The memo's damper acts on the root's
rotation, which is locked, so the post-lock-up motion is undamped, as in eq 14.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy.linalg import eigh
from scipy.optimize import minimize_scalar

from ..case import Case
from ..impact import plastic_impact
from ..result import Deployment, Failure, PostLock, RunFailure, Status, check_periods
from . import ritz_equations as R
from .integrate import NO_LOCKUP, dense, deploy_compiled
from .levels import check_modes
from .solve import Tolerances, integrate_deployment

__all__ = ["deploy", "default_modes", "TOLERANCES"]


def default_modes(k: float) -> int:
    """N when none is given: 2 for k <= 0.3, 4 for k <= 2, 8 for k <= 10, else 16.

    The stated accuracy is the issue's criterion: tau_D within the full model's error bar + 1e-3.
    Measured (bench/convergence_ritz.py, docs/ritz.md; zeta = 0.02, m_T = 1, fixed hub and
    m_R = 1, k = 0.01 .. 100, against Exudyn n_el = 64, dtau = 2.5e-4): this N meets it at every
    k of the study, and is the smallest that does where the two hubs agree on it (N = 4 fails at
    k = 3 by 1.3e-3, N = 8 at k = 30 with the free hub by 3.6e-3); against N = 16 it is within
    7.4e-4 in tau_D and 1.2e-3 in w_lock (N = 2 at k = 0.3), within 3e-4 for 0.3 < k <= 10.
    Fewer modes are faster: the step follows the highest mode's frequency, ~N^2 / sqrt(k)."""
    return 2 if k <= 0.3 else 4 if k <= 2.0 else 8 if k <= 10.0 else 16


POST_LOCK_MODES = 8
"""The fewest modes when the post-lock phase is asked for: the peak root moment after the latch
converges more slowly in N than tau_D.  Measured against the reference table (M_R_peak, its bar):
fixed hub k = 0.1, zeta = 0.02: 0.9749, 1.0263, 1.0254, 1.0306 at N = 2, 4, 8, 16 against
1.0269 +- 0.0061; k = 0.3: 1.6819, 1.7869, 1.8349, 1.8339 against 1.8349 +- 0.0105; k = 1,
zeta = 0: 3.3211, 4.2298, 5.4238, 5.6936 against 5.341 +- 0.25; free hub k = 1: 2.8512, 2.9873,
3.0039, 3.0313 against 3.0347 +- 0.083.  N = 8 is inside the certification allowance in all six
cases tried; N = 16 costs 2-4 s a case (the latched boom's top mode sets the step), N = 8 0.2-0.3 s."""


TOLERANCES = Tolerances(rtol=1e-5, atol=1e-7)
"""Integration tolerances of this level, set by the truncation in N they must not hide.  Against
rtol 1e-11 (docs/ritz.md): damped (zeta = 0.02, the default N, k = 0.01 .. 100, both hubs) tau_D
and w_lock move by <= 6e-8, against a truncation error in N of >= 1.5e-5 (the default N against
2N, k <= 10); undamped (zeta = 0, where the release excites every mode; k = 1, N = 4) by 2e-5,
against a truncation of 9e-3 (N = 8).  rtol 1e-6 takes 1.3x the steps for nothing that matters
(the threshold map's 48 k* agree with rtol 1e-10's in 45, these in 44: the others differ by one
bisection step or are another first crossing); rtol 1e-4 moves undamped tau_D by 1.4e-4.  Steps
grow only as tol^(-1/8): they resolve the highest mode's vibration."""

_PEAK_POINTS = 16    # samples of M_R per post-lock-up step for the peak search (then refined)


def name(modes=None) -> str:
    """The model name in results and tables: ``ritz`` at the default N, else ``ritz:modes=N``
    (the engine spec that makes it)."""
    return "ritz" if check_modes("ritz", modes) is None else f"ritz:modes={modes}"


def deploy(case: Case, modes: int | None = None, *, post_lock_periods: float | None = None,
           tol: Tolerances = TOLERANCES, n_quad: int | None = None) -> Deployment:
    """Deploy ``case`` with the N-mode geometrically exact boom (N = ``modes``, default
    default_modes(case.k)); with ``post_lock_periods`` also the post-lock-up root moment over that many
    periods of the locked N-mode boom's first flexible mode.  ``n_quad``: Gauss points along the
    boom (default ritz_equations.n_quad(N))."""
    model = name(modes)
    N = modes if modes is not None else default_modes(case.k) if post_lock_periods is None else \
        max(default_modes(case.k), POST_LOCK_MODES)
    if post_lock_periods is not None:
        check_periods("post_lock_periods", post_lock_periods)
    b = R.basis(case.m_T, N, n_quad)
    p = R.pack(case, b)
    phase = integrate_deployment(case, model, R.RITZ, p, 2 * (N + 2), tol, lambda y: R.outputs(y, b),
                                 info={"modes": N, "n_quad": len(b.s)})
    result = phase.result
    if post_lock_periods is None or not result.locked:
        return result
    try:
        pl = post_lock(case, b, phase.state, result.tau_D, post_lock_periods, tol)
    except RunFailure as err:
        return dataclasses.replace(result, status=Status.FAILED, reason=f"post-lock-up: {err.reason}",
                                   failure=err.failure)
    return dataclasses.replace(result, post_lock=pl)


def latch(case: Case, b: R.Basis, y: np.ndarray) -> tuple[np.ndarray, float]:
    """The state just after the plastic latch, and the kinetic energy it takes (over kbar)."""
    nd = b.n_modes + 2
    M = R.mass_matrix(y, R.pack(case, b))
    free = [i for i in range(nd) if not (i == 1 and case.fixed_hub)]   # a fixed hub: no v
    G = np.zeros((1, len(free)))
    G[0, 0] = 1.0                                     # the latch stops theta, the first coordinate
    out = y.copy()
    out[nd + np.array(free)], lost = plastic_impact(M[np.ix_(free, free)], G, y[nd:][free])
    out[nd] = 0.0                                     # exactly, not to round-off
    return out, lost


def locked_frequency(case: Case, b: R.Basis) -> float:
    """First flexible frequency (per tau) of the locked N-mode boom, straight along +x at rest
    (linearised), the unit of the post-lock-up window as in every engine."""
    nd = b.n_modes + 2
    y = np.zeros(2 * nd)
    y[0] = math.pi / 2
    M = R.mass_matrix(y, R.pack(case, b))
    keep = list(range(2 if case.fixed_hub else 1, nd))        # v (a free hub) and the modes
    K = np.zeros((nd, nd))
    K[2:, 2:] = b.K / case.k
    om2 = eigh(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)], eigvals_only=True)
    om = np.sqrt(np.clip(om2, 0.0, None))
    return float(om[om > 1e-8 * om.max()][0])


def post_lock(case: Case, b: R.Basis, y_lock: np.ndarray, tau_D: float, periods: float,
              tol: Tolerances, n_points: int = 2001) -> PostLock:
    """Latch, then the locked N-mode boom over ``periods`` first-mode periods (RunFailure if the
    integration breaks down)."""
    y0, e_lost = latch(case, b, y_lock)
    omega_1 = locked_frequency(case, b)
    window = periods * 2.0 * math.pi / omega_1
    p = R.pack(case, b, locked=True)
    nd = b.n_modes + 2
    try:
        status, ts, ys, Fs, n_rhs = deploy_compiled(R.RITZ, p, y0, tau_D, tol.rtol, tol.atol, tau_D + window,
                                                    tol.w_max, tol.max_steps, False)
    except ZeroDivisionError:
        raise RunFailure(Failure.SINGULAR, "the locked boom's mass matrix became singular") from None
    if status != NO_LOCKUP or ts[-1] < tau_D + window * (1 - 1e-12):
        raise RunFailure(Failure.SOLVER, f"the locked boom's integration stopped at tau = {ts[-1]:.6g} "
                                         f"(integrator status {status})")
    moment = lambda tau: R.root_moment(dense(ts, ys, Fs, np.atleast_1d(tau))[2:nd], b)   # noqa: E731
    tau = tau_D + np.linspace(0.0, window, n_points)
    # every step resolves the highest mode kept: _PEAK_POINTS samples per step, and the output's own
    # samples (with one mode the steps are long, and a sample between them may be higher), then the
    # best one polished by a bounded search on the continuous extension
    x = np.linspace(0.0, 1.0, _PEAK_POINTS + 1)[:-1]
    fine = np.union1d(np.append((ts[:-1, None] + x[None, :] * np.diff(ts)[:, None]).ravel(), ts[-1]), tau)
    m = np.abs(moment(fine))
    j = int(np.argmax(m))
    lo, hi = fine[max(j - 1, 0)], fine[min(j + 1, len(fine) - 1)]
    r = minimize_scalar(lambda t: -abs(float(moment(t)[0])), bounds=(lo, hi), method="bounded",
                        options={"xatol": 1e-12 * max(1.0, hi)})
    peak, t_peak = (float(-r.fun), float(r.x)) if -r.fun > m[j] else (float(m[j]), float(fine[j]))
    info = {"modes": b.n_modes, "omega_1": omega_1, "periods": periods, "tau_peak": t_peak,
            "latch_energy_lost": e_lost, "n_steps": int(len(ts) - 1), "n_rhs": int(n_rhs)}
    tau = np.union1d(tau, [t_peak])              # the peak among the samples, as in eq 14's
    return PostLock(tau=tau, M_R=moment(tau), M_R_peak=peak, window=window, info=info)
