"""The memo's closed-form limiting cases: eq (6), eqs (8), (10)-(13), and the rigid boom.

All in the memo's nondimensional variables (tau = omega_p t, w over L).  Where the printed
formula is wrong the derived one is used, and ``printed_*`` keeps the printed one for the errata
(docs/errata.md names the evidence).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import quad
from scipy.optimize import brentq

from ..case import Case, rigid_tau_D  # noqa: F401  (rigid_tau_D lives with the Case: the no-lock-up rule uses it)


@dataclass(frozen=True)
class Inertia:
    """Nondimensional inertial terms of the Appendix, I = H / H_1 (m_R = inf gives I_vv = inf)."""

    I_ww: float
    I_vv: float
    I_vw: float
    I_tw: float   # I_theta_w
    I_tv: float   # I_theta_v

    @classmethod
    def of(cls, case: Case) -> "Inertia":
        m_T = case.m_T
        H1 = case.H1
        return cls(I_ww=(33 / 140 + m_T) / H1, I_vv=(1 + m_T + case.m_R) / H1,
                   I_vw=(3 / 8 + m_T) / H1, I_tw=(11 / 40 + m_T) / H1, I_tv=(1 / 2 + m_T) / H1)


def uncoupled_frequencies(case: Case) -> tuple[float, float, float]:
    """(omega_theta, omega_v, omega_w), eq (6) derived: omega_w = sqrt(3 / (k I_ww)).

    The memo prints omega_w = sqrt(3/k), dropping I_ww (errata E2); its own limits of omega_1 and
    omega_2 (k -> inf and k -> 0) hold only with I_ww kept."""
    return 1.0, 0.0, math.sqrt(3.0 / (case.k * Inertia.of(case).I_ww))


def coupled_frequencies(case: Case) -> tuple[float, float]:
    """(omega_1, omega_2) of eq (9), eqs (12)-(13); independent of m_R (eq 9 has m_R = inf)."""
    I = Inertia.of(case)
    c = 3.0 / case.k
    root = math.sqrt((I.I_ww - c) ** 2 + 4 * c * I.I_tw**2)
    den = 2 * (I.I_ww - I.I_tw**2)
    # omega_1^2 written as (product / omega_2^2) to avoid cancellation at large k
    w2sq = (I.I_ww + c + root) / den
    w1sq = c / (I.I_ww - I.I_tw**2) / w2sq
    return math.sqrt(w1sq), math.sqrt(w2sq)


@dataclass(frozen=True)
class LinearSolution:
    """The linear, undamped, fixed-hub solution of eq (9): eqs (10)-(11)."""

    omega_1: float
    omega_2: float
    b: float
    I_tw: float

    @classmethod
    def of(cls, case: Case) -> "LinearSolution":
        w1, w2 = coupled_frequencies(case)
        Om2 = (w1 / w2) ** 2
        return cls(w1, w2, (w1**2 - Om2) / (1 - Om2), Inertia.of(case).I_tw)

    def theta(self, tau):
        """Eq (10)."""
        return (math.pi / 2) * (1 - self.b * np.cos(self.omega_1 * tau)
                                - (1 - self.b) * np.cos(self.omega_2 * tau))

    def w(self, tau):
        """Eq (11) derived: w/L = -(pi/2 I_tw) sum_i b_i (omega_i^2 - 1)/omega_i^2 cos(omega_i tau),
        b_1 = b, b_2 = 1 - b.  The printed eq (11) has (omega_2^2 - 1)/omega_1 in its first term and
        omega_i (not squared) below: it gives w(0) != 0 (errata E5)."""
        w1, w2, b = self.omega_1, self.omega_2, self.b
        return -(math.pi / (2 * self.I_tw)) * (b * (w1**2 - 1) / w1**2 * np.cos(w1 * tau)
                                               + (1 - b) * (w2**2 - 1) / w2**2 * np.cos(w2 * tau))

    def printed_w(self, tau):
        """Eq (11) as printed (for the errata only)."""
        w1, w2, b = self.omega_1, self.omega_2, self.b
        return -(math.pi / (2 * self.I_tw)) * (b * (w2**2 - 1) / w1 * np.cos(w1 * tau)
                                               + (1 - b) * (w2**2 - 1) / w2 * np.cos(w2 * tau))

    def tau_D(self) -> float:
        """First root of theta(tau) = pi/2 (the transcendental equation of eq 10).

        Scanned with a step well below both periods, then refined with brentq to machine precision."""
        f = lambda t: self.theta(t) - math.pi / 2
        dt = 0.05 * 2 * math.pi / max(self.omega_1, self.omega_2)
        t0, f0 = 0.0, f(0.0)
        while True:
            t1 = t0 + dt
            f1 = f(t1)
            if f0 < 0 <= f1:
                return brentq(f, t0, t1, xtol=1e-15, rtol=4 * np.finfo(float).eps)
            t0, f0 = t1, f1


def rigid_theta(tau, zeta: float):
    """Rigid boom, fixed hub: exact solution of theta'' + 2 zeta theta' + theta = pi/2 from rest.

    The memo's theta_r (after eq 7) omits the sine term, so its theta'(0) = zeta pi/2 != 0
    (errata E6); it is exact only for zeta = 0."""
    wd = math.sqrt(1 - zeta**2)
    return (math.pi / 2) * (1 - np.exp(-zeta * tau) * (np.cos(wd * tau) + zeta / wd * np.sin(wd * tau)))


def printed_rigid_tau_D(zeta: float) -> float:
    """Eq (8) as printed (for the errata only)."""
    return math.pi / (2 * math.sqrt(1 - zeta**2))


@dataclass(frozen=True)
class RigidLock:
    """State of the undamped rigid boom at lock-up (theta = pi/2)."""

    tau_D: float
    theta_dot: float
    v: float
    v_dot: float


def rigid_lock(case: Case) -> RigidLock:
    """Rigid boom, undamped, fixed or free hub: the lock-up state from two first integrals.

    y-momentum I_vv v' - I_tv sin(theta) theta' = 0 gives v = (I_tv/I_vv)(1 - cos theta); energy
    conservation gives mu(theta) theta'^2 = (pi/2)^2 - (pi/2 - theta)^2, mu = 1 - c sin^2 theta,
    c = I_tv^2 / I_vv (c = 0 for a fixed hub).  At lock theta' = (pi/2)/sqrt(1 - c), v = I_tv/I_vv,
    v' = v theta'; with theta = (pi/2)(1 - cos p), tau_D = int_0^{pi/2} sqrt(mu) dp (smooth).
    Holds for the derived eq (7); the printed eq (7) conserves neither (errata E4)."""
    if case.zeta:
        raise ValueError("rigid_lock is the undamped case (zeta = 0)")
    if case.fixed_hub:
        return RigidLock(tau_D=math.pi / 2, theta_dot=math.pi / 2, v=0.0, v_dot=0.0)
    I = Inertia.of(case)
    c = I.I_tv**2 / I.I_vv

    def integrand(p):
        th = (math.pi / 2) * (1 - math.cos(p))
        return math.sqrt(1 - c * math.sin(th) ** 2)

    tau_D = quad(integrand, 0.0, math.pi / 2, epsabs=0.0, epsrel=1e-12)[0]
    theta_dot = (math.pi / 2) / math.sqrt(1 - c)
    v = I.I_tv / I.I_vv
    return RigidLock(tau_D=tau_D, theta_dot=theta_dot, v=v, v_dot=v * theta_dot)
