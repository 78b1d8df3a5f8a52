"""The memo's case as a Scenario: booms of ANCF cable elements on a hub, root spring, latch.

Scaled units (``units``): L = 1, EI = 1, kbar = k, and the boom mass chosen so that
omega_p = 1 (memo eq 5), so Exudyn's time *is* tau and every length is already over L.

Geometry is the memo's (eqs A4-A5): boom A starts along +y and its root turns from +y towards
+x by theta, root tangent e1 = (sin th, cos th), transverse e2 = (-cos th, sin th).  The full
model adds boom B, the mirror image about the y axis (it opens towards -x).

The spring T = kbar (pi/2 - theta) - c theta_dot is preloaded by pi/2 at tau = 0 and neutral at
lock-up, as in the memo.  ``build_model`` assembles the Spec's Scenario (models/assembly.py).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Callable

import numpy as np

from .. import scenario as S
from ..case import Case, ParameterError, SIBoom, positive

from .assembly import Model, assemble


@dataclass(frozen=True)
class Units:
    """The scaled unit system of one case: L = EI = 1, omega_p = 1 (so t = tau)."""

    L: float
    EI: float
    kbar: float       # = k EI / L
    m_boom: float     # mbar_B, from omega_p^2 = kbar / ((mbar_T + mbar_B/3) L^2) = 1
    m_tip: float
    m_hub: float      # half hub mass mbar_R (inf: fixed hub)
    c: float          # root damper, zeta = c omega_p / (2 kbar)


def units(case: Case) -> Units:
    m_boom = case.k / case.H1
    return Units(L=1.0, EI=1.0, kbar=case.k, m_boom=m_boom, m_tip=case.m_T * m_boom,
                 m_hub=case.m_R * m_boom, c=2.0 * case.zeta * case.k)


MEMO_LATCHES = (S.RigidLatch, S.SpringLatch)
"""The latches of the memo's case: rigid (the memo's), or a compliant spring-damper."""


def Latch(stiffness: float | None = None, damping: float = 0.0):
    """Deprecated alias, issue 23: the scenario's latches are the one latch type; this gives
    ``scenario.RigidLatch()`` for stiffness None, else ``scenario.SpringLatch(stiffness, damping)``."""
    return S.RigidLatch() if stiffness is None else S.SpringLatch(stiffness, damping)


@dataclass(frozen=True)
class Spec:
    """Everything the builder needs; ``spec(case, ...)`` makes one from a case.

    spring_law: None for the memo's linear spring-damper (Exudyn's C++ connector), else a
    function T(theta, theta_dot) -> moment in the theta sense, called by Exudyn inside every
    Newton iteration (slower; for user scenarios).  The case's root damper acts on top of it:
    the drive is T(theta, theta_dot) - c theta_dot with c = 2 zeta kbar (units.c), so a law
    that holds its own damping goes with zeta = 0 (scenario.LawDrive's damping rule).
    """

    units: Units
    n_el: int = 16
    axial_factor: float = 1e5          # EA L^2 / EI; spec() sets axial_factor_for(k) (inextensible)
    full: bool = False                 # two booms on one free hub (else the symmetric half)
    hub_radius: float = 0.1            # only sets the full model's hub inertia m r^2 / 2
    spring_law: Callable[[float, float], float] | None = None
    latch: S.RigidLatch | S.SpringLatch = field(default_factory=S.RigidLatch)


AXIAL_STRAIN = 3e-6
"""Target of the centrifugal axial strain, which scales as m_B theta'^2 L / EA ~ k / axial_factor
in these units (m_B = k/H1, EI = 1): measured, tau_D at k = 100 is 0.6996 with EA L^2/EI = 1e5,
0.8019 with 1e6, 0.8047 with 1e7 and 0.8044 with 1e8 (n_el 64-128, zeta = 0.02), and at k = 30,
0.5154, 0.5120, 0.5140, 0.5140; with axial_factor = k / AXIAL_STRAIN the answers move by < 5e-4
when it grows 10x (docs/models.md, "Axial stiffness")."""
AXIAL_MIN = 1e3
"""Floor of axial_factor: at EA L^2/EI = 1e2 the cable no longer converges (measured: Newton fails
at k = 1e-7 and 1e-8), at 1e3 it agrees with 1e5 within 3e-5 in tau_D and w_lock at k = 0.01."""


def axial_factor_for(k: float) -> float:
    """EA L^2 / EI for stiffness parameter k: the same small axial strain at every k, so the
    boom is inextensible where k is large and the axial terms' round-off (~ EA) stays far below
    the driving torque k pi/2 where k is small (see solver.residual_floor)."""
    return max(AXIAL_MIN, k / AXIAL_STRAIN)


def spec(case: Case, **options) -> Spec:
    """A Spec for ``case``; options are Spec fields (m_tip etc. can be changed via units);
    axial_factor None or absent: axial_factor_for(case.k)."""
    unknown = set(options) - (set(Spec.__dataclass_fields__) - {"units"})
    if unknown:
        raise ParameterError(f"unknown option(s) {sorted(unknown)}")
    if options.get("axial_factor") is None:
        options["axial_factor"] = axial_factor_for(case.k)
    s = Spec(units=units(case), **options)
    check(s)
    return s


def check(s: Spec) -> None:
    """Validate a Spec; the message names the parameter."""
    if isinstance(s.n_el, bool) or not isinstance(s.n_el, (int, np.integer)) or s.n_el < 1:
        raise ParameterError(f"n_el must be an integer >= 1, got {s.n_el!r}")
    if not (isinstance(s.axial_factor, (int, float)) and math.isfinite(s.axial_factor)
            and s.axial_factor >= 1.0):
        raise ParameterError(f"axial_factor must be a finite number >= 1, got {s.axial_factor!r}")
    if not (isinstance(s.hub_radius, (int, float)) and s.hub_radius > 0):
        raise ParameterError(f"hub_radius must be > 0, got {s.hub_radius!r}")
    if s.spring_law is not None and not callable(s.spring_law):
        raise ParameterError("spring_law must be None or a function T(theta, theta_dot)")
    if type(s.latch) not in MEMO_LATCHES:
        raise ParameterError(f"latch must be a scenario.RigidLatch or SpringLatch, got {s.latch!r}")
    s.latch.check("latch")


def memo_scenario(case: Case, *, tau_max: float = 10.0, **options) -> S.Scenario:
    """The memo's case as a Scenario (options: Spec fields, as ``spec``)."""
    return scenario_of(spec(case, **options), tau_max=tau_max)


def si_scenario(boom: SIBoom, *, tau_max: float = 10.0, dtau: float | None = None, **options) -> S.Scenario:
    """The memo's case of an SI boom as a Scenario in SI units (m, kg, s, N m): the same
    configuration as ``memo_scenario(boom.case(), ...)`` with the boom's own L, EI, masses, kbar
    and c, the end at tau_max / omega_p, the step dtau / omega_p (None: the scenario's default),
    and the boom's Scales (1/omega_p, L, EI/L), so its nondimensional outputs are the memo's and
    ``boom.si`` turns the memo's answers into its SI ones.  options: Spec fields."""
    if not isinstance(boom, SIBoom):
        raise ParameterError(f"boom must be a boomdeploy.SIBoom, got {boom!r}")
    s = spec(boom.case(), **options)
    s = replace(s, units=Units(L=boom.L, EI=boom.EI, kbar=boom.kbar, m_boom=boom.m_boom, m_tip=boom.m_tip,
                               m_hub=boom.m_hub_half, c=boom.c))
    sc = scenario_of(s, tau_max=boom.seconds(positive("tau_max", tau_max)))
    solver = S.Solver(dt=None if dtau is None else boom.seconds(positive("dtau", dtau)))
    return replace(sc, scales=boom.scales, solver=solver)


def scenario_of(s: Spec, tau_max: float = 10.0) -> S.Scenario:
    """The Scenario of a builder Spec: boom A along +y turning clockwise to +x, in the full model
    boom B its mirror image (counter-clockwise to -x), both locking at pi/2 relative to the hub;
    the half model's hub guided along y, the full model's free (mass 2 mbar_R, inertia of a disc
    of radius hub_radius L); the run ends at lock-up or tau_max."""
    check(s)
    u = s.units
    if math.isinf(u.m_hub):
        hub = S.FixedHub()
    elif s.full:
        hub = S.FreeHub(mass=2.0 * u.m_hub, inertia=0.5 * 2.0 * u.m_hub * (s.hub_radius * u.L) ** 2)
    else:
        hub = S.GuidedHub(mass=u.m_hub, direction=(0.0, 1.0))
    if s.spring_law is None:
        drive = S.SpringDrive(stiffness=u.kbar, damping=u.c)
    else:
        law = s.spring_law

        def spring_law(theta, theta_dot, t):
            return law(theta, theta_dot)
        spring_law.__name__ = getattr(law, "__name__", "spring_law")
        drive = S.LawDrive(law=spring_law, damping=u.c)
    boom = S.Boom(length=u.L, EI=u.EI, mass_per_length=u.m_boom / u.L, tip_mass=u.m_tip,
                  EA=s.axial_factor * u.EI / u.L**2, direction=(0.0, 1.0), sense=-1, drive=drive,
                  lock_angle=math.pi / 2, latch=s.latch, n_el=int(s.n_el), name="A")
    booms = (boom, replace(boom, sense=1, name="B")) if s.full else (boom,)
    return S.Scenario(hub=hub, booms=booms, end=S.End(time=tau_max, event="all-locked"), name="memo")


def build_model(s: Spec) -> Model:
    """Assemble the half (or full) model of Spec ``s`` in the undeformed start state."""
    return assemble(scenario_of(s), spec=s)
