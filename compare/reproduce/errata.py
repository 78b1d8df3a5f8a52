"""The numerical consequence of each erratum of docs/errata.md (E1..E7), computed."""
from __future__ import annotations

import math

import numpy as np
import scipy.linalg as sl

from ...case import Case, SIBoom
from ...examples import ShuttleArm
from ...reduced import beam_fe
from ...reduced import closed_form as cf
from ...reduced import postlock
from ..engines import ReducedEngine
from .evidence import solve

INF = math.inf


def errata_consequences() -> list[dict]:
    """The numerical consequence of each erratum of docs/errata.md, computed."""
    rows = []
    b = ShuttleArm().boom()
    c = SIBoom(**{**b.__dict__, "c": 0.02 * 2 * math.sqrt(b.kbar * b.J)})
    printed_si = c.c * c.omega_p / (2 * math.sqrt(c.kbar))
    printed_g = (c.c * 1e7) * c.omega_p / (2 * math.sqrt(c.kbar * 1e7))   # the same boom in g, cm
    rows.append({"erratum": "E1 zeta", "quantity": "printed zeta for a 2 % damper (RMS boom), SI vs g-cm-s units",
                 "printed": f"{printed_si:.4g} vs {printed_g:.4g}", "derived": f"{c.case().zeta:.4g} in any units"})
    big = Case(1e6)
    w1, _ = cf.coupled_frequencies(big)
    rows.append({"erratum": "E2 eq (6)", "quantity": "omega_1 / omega_w at k = 1e6 (should tend to 1)",
                 "printed": f"{w1 / math.sqrt(3 / big.k):.6f}", "derived": f"{w1 / cf.uncoupled_frequencies(big)[2]:.6f}"})
    for k in (1.0, 10.0):
        a, p = solve("f4", k), solve("f4-printed", k)
        rows.append({"erratum": "E3 (A10)", "quantity": f"f4 tau_D, w_lock at k = {k:g}",
                     "printed": f"{p.tau_D:.5f}, {p.w_lock:.4f}", "derived": f"{a.tau_D:.5f}, {a.w_lock:.4f}"})
    for m_R in (0.1, 1.0):
        case = Case(1.0, m_R=m_R)
        p = ReducedEngine("rigid-printed")(case)
        rows.append({"erratum": "E4 eq (7)", "quantity": f"rigid tau_D, m_R = {m_R:g}, m_T = 1",
                     "printed": f"{p.tau_D:.5f}", "derived": f"{cf.rigid_lock(case).tau_D:.5f}"})
    sol = cf.LinearSolution.of(Case(1.0))
    rows.append({"erratum": "E5 eq (11)", "quantity": "w/L at tau = 0 (must be 0), k = 1",
                 "printed": f"{float(sol.printed_w(0.0)):.4g}", "derived": f"{float(sol.w(0.0)):.2g}"})
    for z in (0.02, 0.2):
        rows.append({"erratum": "E6 eq (8)", "quantity": f"rigid tau_D, zeta = {z:g}",
                     "printed": f"{cf.printed_rigid_tau_D(z):.5f}", "derived": f"{cf.rigid_tau_D(z):.5f}"})
    k = 0.1
    for m_R in (INF, 1.0):
        scale = math.sqrt(Case(k, m_R=m_R).H1 / k)
        md = postlock.modes(Case(k, m_R=m_R), 3)
        K, M = beam_fe.matrices(-m_R / 2, -0.5, 200)
        lam = np.sort(sl.eig(K, M, right=False).real)
        growth = math.sqrt(-lam[0]) * scale if lam[0] < 0 else 0.0
        rows.append({"erratum": "E7 eq (14) BCs", "quantity": f"post-lock modes, k = 0.1, m_T = 1, m_R = {m_R:g}",
                     "printed": f"unstable: W grows as exp({growth:.4g} tau)" if growth else "stable",
                     "derived": "omega = " + ", ".join(f"{w:.5g}" for w in md.omega)})
    return rows
