"""The deployment case: the memo's three nondimensional parameters plus root damping.

Symbols (NASA TM-87617, SYMBOLS list):

- ``k``     nondimensional stiffness, k = kbar L / EI (kbar: root spring constant)
- ``m_R``   mbar_R / mbar_B, half the hub mass over the boom mass; ``inf`` fixes the hub
- ``m_T``   mbar_T / mbar_B, tip mass over boom mass
- ``zeta``  damping ratio of the rigid pendulum mode, zeta = c / (2 sqrt(kbar J)),
            J = (mbar_T + mbar_B/3) L^2.  The memo prints zeta = c omega_p / (2 sqrt(kbar)), which
            is not dimensionless (N m s * 1/s / sqrt(N m)); the form that makes its damping matrix
            D = diag(2 zeta, 0, 0) right is zeta = c omega_p / (2 kbar).  See docs/errata.md (E1).
- ``tau``   nondimensional time, tau = omega_p t, omega_p^2 = kbar / J (eq 5).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .checks import ParameterError, nonnegative, positive, real  # noqa: F401  (every layer imports them from here)
from .units import Scales
from .units import UNITS, unit  # noqa: F401  deprecated alias, issue 23 (boomdeploy.units)

REPRESENTABLE = (2.0**-511, 2.0**511)
"""The range of a case's nonzero parameters (about 1.5e-154 to 6.7e153): within it the product
and the ratio of any two, which the equations form (k m_T, 3/k, m_R/m_T, ...), are normal finite
doubles; outside it they underflow to subnormals or zero (k = 1e-320 gave a history of repeated
zeros) or overflow to inf."""


def representable(name: str, x: float, zero: bool = False) -> float:
    """``x`` if it lies within REPRESENTABLE (or is 0, where ``zero`` allows it), else a ParameterError."""
    lo, hi = REPRESENTABLE
    if not (lo <= abs(x) <= hi or (zero and x == 0)):
        raise ParameterError(f"{name} must be {'0 or ' if zero else ''}within [{lo:.3g}, {hi:.3g}] in magnitude: "
                             f"beyond it products and ratios of two parameters leave double precision, got {x:g}")
    return x


def rigid_tau_D(zeta: float) -> float:
    """Lock-up time of the damped rigid boom on a fixed hub, the first pi/2 of the exact
    theta'' + 2 zeta theta' + theta = pi/2 from rest: (pi/2 + arcsin zeta) / sqrt(1 - zeta^2).

    The memo's eq (8), pi / (2 sqrt(1 - zeta^2)), is the root of its approximate theta_r
    (docs/errata.md, E6)."""
    return (math.pi / 2 + math.asin(zeta)) / math.sqrt(1 - zeta**2)


TAU_MAX_MIN = 1e-6
"""The shortest no-lock-up limit an engine takes: by tau = 1e-6 the root has turned only
theta = (pi/2)(1 - cos tau) ~ 8e-13 from rest, and a shorter run's states and times sink into the
round-off of the start (tau_max = 1e-300 gave histories of repeated zero times)."""


M_T_MAX = 1e8
"""The heaviest tip, over the boom's mass: the deployment mass matrix's determinant is
(H_1 H_2 - H_3^2) / H_1^2 ~ 0.019 / m_T of its entries (memo Appendix), so beyond 1e8 fewer than
8 of double precision's 16 digits are left in it (ritz and rigid at m_T = 6e153 reported a
singular matrix or a blow-up)."""


def check_tau_max(name: str, value) -> float:
    """A no-lock-up limit: a finite number >= TAU_MAX_MIN, else a ParameterError naming it."""
    x = positive(name, value)
    if x < TAU_MAX_MIN:
        raise ParameterError(f"{name} must be >= {TAU_MAX_MIN:g} (before it theta has not left rest beyond "
                             f"round-off), got {x:g}")
    return x


TAU_LIMIT_FACTOR = 3.0
"""The no-lock-up limit is at least this many damped rigid lock-up times (rigid_tau_D): a free
hub only shortens the rigid time, and flexible booms below the threshold lock within a few
percent of it (docs/reproduce.md), so a case still unlocked by then does not lock."""


@dataclass(frozen=True)
class Case:
    """One deployment case in the memo's nondimensional parameters (validated on construction)."""

    k: float
    m_T: float = 1.0
    m_R: float = math.inf
    zeta: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "k", representable("k", positive("k", self.k)))
        m_T = representable("m_T", nonnegative("m_T", self.m_T), zero=True)
        if m_T > M_T_MAX:
            raise ParameterError(f"m_T must be at most {M_T_MAX:g}: the mass matrix's determinant is ~0.019 / m_T "
                                 "of its entries, and beyond it fewer than 8 of double precision's digits are left, "
                                 f"got {m_T:g}")
        object.__setattr__(self, "m_T", m_T)
        m_R = positive("m_R", self.m_R, allow_inf=True)
        object.__setattr__(self, "m_R", m_R if math.isinf(m_R) else representable("m_R", m_R))
        zeta = nonnegative("zeta", self.zeta)
        if zeta >= 1:
            raise ParameterError(f"zeta must be < 1 (under-damped pendulum mode), got {zeta}")
        representable("zeta", zeta, zero=True)
        object.__setattr__(self, "zeta", zeta)

    @property
    def H1(self) -> float:
        """H_1 = 1/3 + m_T (Appendix): the rigid boom's inertia about the root over mbar_B L^2."""
        return 1.0 / 3.0 + self.m_T

    def tau_limit(self, floor: float) -> float:
        """The default no-lock-up limit of an engine: max(floor, TAU_LIMIT_FACTOR rigid_tau_D(zeta)),
        so that heavy damping (zeta -> 1, tau_Dr -> inf) never reads as no lock-up."""
        return max(floor, TAU_LIMIT_FACTOR * rigid_tau_D(self.zeta))

    @property
    def fixed_hub(self) -> bool:
        """m_R = inf: the hub does not move, the v row is struck (memo eq 9)."""
        return math.isinf(self.m_R)

    def as_dict(self) -> dict:
        """JSON-safe parameters (m_R = inf written as the string "inf")."""
        return {"k": self.k, "m_T": self.m_T, "m_R": "inf" if self.fixed_hub else self.m_R,
                "zeta": self.zeta}

    @classmethod
    def from_dict(cls, d: dict) -> "Case":
        return cls(k=d["k"], m_T=d["m_T"], m_R=float(d["m_R"]), zeta=d["zeta"])


@dataclass(frozen=True)
class SIBoom:
    """One boom of the symmetric pair in SI units; ``case`` gives its nondimensional Case.

    EI [N m^2], L [m], m_boom [kg], m_tip [kg], m_hub_half [kg] (half the hub mass, inf for a
    fixed hub), kbar [N m/rad], c [N m s/rad].

    The memo's nondimensional answers come back in SI through its unit system ``scales`` (time
    1/omega_p, length L, moment EI/L; boomdeploy.units): ``si(x, kind)`` (and the named ones:
    seconds for tau, metres for w/L, v/L or a position over L, radians_per_second for dtheta/dtau,
    newton_metres for M_R, joules for an energy over EI/L, newtons for a force over EI/L^2) and
    ``nondimensional(x, kind)`` the way back.  A scenario converts by the same Scales, so an SI
    scenario's nondimensional outputs are the memo's (models.si_scenario).
    """

    EI: float
    L: float
    m_boom: float
    m_tip: float
    m_hub_half: float
    kbar: float
    c: float = 0.0

    def __post_init__(self):
        for name in ("EI", "L", "m_boom", "kbar"):
            object.__setattr__(self, name, positive(name, getattr(self, name)))
        object.__setattr__(self, "m_tip", nonnegative("m_tip", self.m_tip))
        object.__setattr__(self, "m_hub_half", positive("m_hub_half", self.m_hub_half, allow_inf=True))
        object.__setattr__(self, "c", nonnegative("c", self.c))
        self.case()  # the damper must leave the pendulum mode under-damped

    @property
    def J(self) -> float:
        """Rigid boom inertia about the root, (mbar_T + mbar_B/3) L^2 [kg m^2]."""
        return (self.m_tip + self.m_boom / 3.0) * self.L**2

    @property
    def omega_p(self) -> float:
        """Rigid pendulum frequency [rad/s], omega_p^2 = kbar / J."""
        return math.sqrt(self.kbar / self.J)

    @property
    def moment_scale(self) -> float:
        """EI / L [N m]: M_R in the memo's units times this is N m."""
        return self.EI / self.L

    def case(self) -> Case:
        return Case(k=self.kbar * self.L / self.EI, m_T=self.m_tip / self.m_boom,
                    m_R=self.m_hub_half / self.m_boom,
                    zeta=self.c * self.omega_p / (2.0 * self.kbar))

    @property
    def scales(self) -> Scales:
        """The memo's unit system in SI (time 1/omega_p, length L, moment EI/L), a scenario's Scales."""
        return Scales(time=1.0 / self.omega_p, length=self.L, moment=self.moment_scale)

    def unit(self, kind: str | None) -> float:
        """One nondimensional unit of ``kind`` (None: an angle) in SI."""
        return self.scales.unit(kind)

    def si(self, x, kind: str | None):
        """A nondimensional value (or array) of ``kind`` in SI units."""
        return self.scales.dimensional(x, kind)

    def nondimensional(self, x, kind: str | None):
        """An SI value (or array) of ``kind`` in the memo's units."""
        return self.scales.nondimensional(x, kind)

    def seconds(self, tau):
        """Time in seconds for nondimensional time tau (eq 5)."""
        return self.si(tau, "time")

    def metres(self, x):
        """Metres for a length over L (w/L, v/L, a position)."""
        return self.si(x, "length")

    def radians_per_second(self, theta_dot):
        """rad/s for a rate dtheta/dtau."""
        return self.si(theta_dot, "rate")

    def newton_metres(self, M_R):
        """Root bending moment in N m for M_R / (EI/L)."""
        return self.si(M_R, "moment")

    def joules(self, E):
        """Joules for an energy over EI/L."""
        return self.si(E, "energy")

    def newtons(self, F):
        """Newtons for a force over EI/L^2."""
        return self.si(F, "force")

    @classmethod
    def from_case(cls, case: Case, EI: float, L: float, m_boom: float) -> "SIBoom":
        """The way back: the SI boom that has ``case`` for given EI, L and boom mass."""
        EI, L, m_boom = (positive(n, x) for n, x in (("EI", EI), ("L", L), ("m_boom", m_boom)))
        kbar = case.k * EI / L
        J = case.H1 * m_boom * L**2
        c = 2.0 * case.zeta * math.sqrt(kbar * J)
        return cls(EI=EI, L=L, m_boom=m_boom, m_tip=case.m_T * m_boom,
                   m_hub_half=case.m_R * m_boom, kbar=kbar, c=c)
