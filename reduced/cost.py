"""What a reduced-level deployment costs, estimated before it runs (boomdeploy.cost).

The compiled DOP853 takes steps that resolve the system's fastest vibration, so a solve's step
count is about STEPS_PER_RADIAN times the radians that mode turns through before lock-up.  For the
derived levels (eq 3) the fastest mode is the top frequency of the linearised eq 3, K = diag(1, 0,
3/k) against M(theta), which grows as omega* sqrt(3/k) as k -> 0 (eq 13); for ``ritz`` it is the
N-th clamped-free mode, ~ N^2 / sqrt(k).  A case is expected to lock by LOCK_FACTOR rigid lock-up
times (the memo's fig 5: the flexible booms lock near the rigid time below the threshold, earlier
above it); one that does not runs on to tau_max, and max_steps ends it there.
"""
from __future__ import annotations

import functools
import math
from fractions import Fraction


from ..case import Case, ParameterError, rigid_tau_D
from ..cost import Cost, rayleigh_frequency
from . import levels

STEPS_PER_RADIAN = 3.0
"""Steps of the derived levels' DOP853 (rtol 1e-10) per radian of the fastest mode: 2.65 at k = 1e-6,
2.9 at k = 1e-3 (f4, m_T = 1, fixed hub; bench/bench_cost.py prints the estimate beside the count)."""

RITZ_STEPS = 17.0
"""Steps of the ritz level (rtol 1e-5) per unit tau per N^2 / sqrt(k): 6669 steps to tau_D = 1.52 at
N = 16, k = 1; 63748 at k = 0.01 (bench/bench_cost.py)."""

SECONDS_PER_STEP = 4e-6
"""CPU seconds a derived level's step costs (3.2-3.9 us, bench/bench_cost.py)."""

RITZ_SECONDS_PER_STEP = 1e-6
"""CPU seconds per N^2 that a ritz step costs (0.9-1.0 us N^2 at N = 8 .. 24, bench/bench_cost.py)."""

LOCK_FACTOR = 2.0
"""The expected deployment lasts at most this many damped rigid lock-up times (see the module)."""

STARTUP_STEPS = 50
"""Steps a solve takes whatever its frequencies (the start and the lock-up's location: 10-44 at
k >= 10, bench/bench_cost.py)."""


def _top(a, b, c, q: float) -> float:
    """The larger omega^2 of M = [[a, b], [b, c]] (exact Fractions), K = diag(1, q): the root of
    det(M) w^2 - (c + a q) w + q = 0 (sum and product of the roots: no cancellation there)."""
    det = float(a * c - b * b)              # exact first: its terms cancel to ~1/m_T for a heavy tip
    tr = float(c) + float(a) * q
    x = 4.0 * det * q / tr / tr             # in (0, 1]; tr * tr overflows at k ~ 1e-154
    return tr / (2.0 * det) * (1.0 + math.sqrt(max(1.0 - x, 0.0)))


@functools.lru_cache(maxsize=4096)      # a sweep's check and estimate ask twice per point
def fastest_frequency(case: Case, flexible: bool = True) -> float:
    """The highest natural frequency (in tau) of the linearised eq 3, M(theta) d'' + K d = 0, at
    theta = 0 and pi/2 (where sin theta, the only theta in M, is extreme); a rigid boom (w = 0,
    eq 7) has only its pendulum mode, 1.  M is formed from H_1..H_6 (Appendix) in exact rational
    arithmetic: det M = (H_1 H_2 - H_3^2) / H_1^2 is ~0.019 / m_T for a heavy tip, a difference of
    terms near 1 that floats lose (a tip 1e30 times the boom's gave a singular M).  The hub's v,
    which has no stiffness, is eliminated (its row's Schur complement); a fixed hub has none (eq 9)."""
    if not flexible:
        return 1.0
    m = Fraction(case.m_T)
    H1, H2, H3, H4, H5 = Fraction(1, 3) + m, Fraction(33, 140) + m, Fraction(11, 40) + m, Fraction(1, 2) + m, \
        Fraction(3, 8) + m
    q = 3.0 / case.k
    # theta, w block of M H_1 (the common factor H_1 scales M and leaves K: omega^2 = H_1 * root)
    top = _top(H1, -H3, H2, q * 1.0) if case.fixed_hub else 0.0
    if not case.fixed_hub:
        H6 = 1 + m + Fraction(case.m_R)
        for s in (0, 1):                     # minus M_dv M_vv^-1 M_vd, in M H_1 units
            top = max(top, _top(H1 - H4 * H4 * s / H6, -H3 + H4 * H5 * s / H6, H2 - H5 * H5 * s / H6, q))
    return math.sqrt(float(H1) * top)


def modes_of(case: Case, modes: int | None, post_lock_periods: float | None) -> int:
    """The N a ritz deployment of ``case`` uses (reduced/ritz.py ``deploy``)."""
    from .ritz import POST_LOCK_MODES, default_modes

    if modes is not None:
        return modes
    return default_modes(case.k) if post_lock_periods is None else max(default_modes(case.k), POST_LOCK_MODES)


def estimate(case: Case, level: str, *, modes: int | None = None, tau_max: float,
             post_lock_periods: float | None = None, lock_factor: float = LOCK_FACTOR) -> tuple[float, Cost]:
    """(the deployment's expected steps, the Cost of the whole run) of ``level`` on ``case``, for a
    lock-up by ``lock_factor`` rigid lock-up times."""
    tau_end = min(tau_max, lock_factor * rigid_tau_D(case.zeta))
    window = 0.0 if post_lock_periods is None else post_lock_periods * 2 * math.pi / rayleigh_frequency(case)
    if levels.level(level).equations == "ritz":
        N = modes_of(case, modes, post_lock_periods)
        # steps per unit tau: RITZ_STEPS was measured at m_T = 1, fixed hub; the mass ratios scale the
        # fast modes as they scale eq 3's (a heavy tip raises them as sqrt(m_T))
        scale = fastest_frequency(case) / fastest_frequency(Case(case.k))
        rate = RITZ_STEPS * N * N / math.sqrt(case.k) * scale
        steps = STARTUP_STEPS + rate * tau_end
        total = steps + rate * window                           # the locked boom: the same modes
        return steps, Cost.of_steps(total, RITZ_SECONDS_PER_STEP * N * N,
                                    f"{level} at N = {N}: ~{total:.3g} steps of the compiled solve")
    steps = STARTUP_STEPS + STEPS_PER_RADIAN * tau_end * fastest_frequency(case, levels.level(level).flexible)
    return steps, Cost.of_steps(steps, SECONDS_PER_STEP, f"{level}: ~{steps:.3g} steps of the compiled solve")


def check(case: Case, level: str, *, modes: int | None, tau_max: float, max_steps: int) -> None:
    """Refuse a case whose deployment would take more steps than the solver's max_steps even if it
    locked at the rigid time (as it does below the threshold): it would end failed after them
    (k -> 0: the boom's vibration, ~sqrt(3/k), sets the step, while the boom is rigid to
    |w/L| ~ k and the rigid level answers)."""
    steps, _ = estimate(case, level, modes=modes, tau_max=tau_max, lock_factor=1.0)
    if steps <= max_steps:
        return
    tau = min(tau_max, rigid_tau_D(case.zeta))
    omega = fastest_frequency(case, levels.level(level).flexible)
    causes = []
    if omega > 10:           # a flexural mode, not the pendulum (omega = 1), sets the step
        causes.append(f"its step follows the boom's vibration, {omega:.3g} rad per unit tau (~sqrt(3 m_T / k)): a "
                      "boom this stiff against its spring barely bends, and the rigid level (--model rigid) answers")
    if tau > 10:             # heavy damping stretches the deployment
        causes.append(f"the damped lock-up takes tau ~ {tau:.3g}: less damping")
    raise ParameterError(f"the {level} level cannot integrate k = {case.k:g}, m_T = {case.m_T:g}, zeta = "
                         f"{case.zeta:.15g}: lock-up would take ~{steps:.3g} steps, beyond its max_steps = "
                         f"{max_steps}; " + "; ".join(causes))
