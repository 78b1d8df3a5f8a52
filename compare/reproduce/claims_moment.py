"""Claims C14-C18: the root damper (fig 8), the post-lock-up root moment (fig 9), the Shuttle arm's
k, and the rigid deployment time (fig 7)."""
from __future__ import annotations

import math

import numpy as np

from .evidence import Evidence
from .verdict import Cause, Fault, Finding, agree, claim, combine, fmt


@claim("C14", "A root damper (2 %) attenuates the boom's flexural vibration during deployment (k = 0.16)",
       "attenuates", "ratio < 1 for f4 and Exudyn")
def damper_attenuates(e: Evidence) -> Finding:
    att = e.damping.attenuation
    return Finding({f"RMS w/L second half, damped/undamped, {m}": v for m, v in att.items()},
                   agree(all(v < 1 for v in att.values())),
                   lambda: Cause(Fault.MEMO, "the damped/undamped RMS ratio is "
                                 + ", ".join(f"{v:.3g} ({m})" for m, v in att.items() if v >= 1)))


@claim("C15", "Under the rigid-deployment assumption the peak root moment is proportional to the square root of "
       "the spring constant", "M_R ~ k^0.5", "|exponent - 0.5| < 0.02")
def rigid_moment_sqrt_k(e: Evidence) -> Finding:
    slope = float(np.polyfit(np.log(e.moments.k), np.log(e.moments.rigid), 1)[0])
    return Finding({"fitted exponent": slope}, agree(abs(slope - 0.5) < 0.02),
                   lambda: Cause(Fault.MODEL, f"fitted exponent {slope:.4g}, where the law is exact for the rigid "
                                 "deployment (docs/errata.md, note): the modal series of eq (14) is cut off"))


def fraction_above(a, b) -> float:
    """The fraction of points with a > b; a failed point (nan) is left out, not counted as below."""
    ok = np.isfinite(a) & np.isfinite(b)
    return float(np.mean(a[ok] > b[ok])) if ok.any() else math.nan


@claim("C16", "Neglecting flexibility during deployment under-predicts the peak root moment (nonconservative) "
       "for essentially all k", "flexible > rigid",
       "flexible peak above the rigid-deploy peak for >= 90 % of the k grid (f4 and Exudyn)")
def rigid_moment_nonconservative(e: Evidence) -> Finding:
    m = e.moments
    frac_f4, frac_ex = fraction_above(m.f4, m.rigid), fraction_above(m.exudyn.finest, m.rigid)

    def cause():
        parts = []
        if frac_f4 < 0.9:
            parts.append((Fault.MEMO, "f4's own peak is below the rigid-deploy one at k = "
                          + ", ".join(f"{k:.3g}" for k, a, b in zip(m.k, m.f4, m.rigid) if a <= b)))
        if frac_ex < 0.9:
            below = [(k, b - a, hi - lo) for k, a, b, lo, hi in zip(m.k, m.exudyn.finest, m.rigid, m.exudyn.lo,
                                                                     m.exudyn.hi) if a <= b]
            beyond = [x for x in below if x[1] > x[2]]      # below by more than the discretisations' spread
            text = lambda xs: ", ".join(f"{d:.3g} at k = {k:.3g} (spread {s:.3g})" for k, d, s in xs)  # noqa: E731
            if 1 - len(beyond) / len(m.k) < 0.9:
                parts.append((Fault.MEMO, f"Exudyn's peak is below the rigid-deploy one by more than its "
                              f"discretisations' spread at {len(beyond)} of {len(m.k)} k: {text(beyond)}"))
            else:
                parts.append((Fault.MODEL, f"Exudyn's peak is below the rigid-deploy one within its "
                              f"discretisations' spread: {text(below)}"))
        return combine(parts)

    return Finding({"fraction of k with f4 > rigid": frac_f4, "Exudyn > rigid": frac_ex},
                   agree(frac_f4 >= 0.9 and frac_ex >= 0.9, frac_f4 >= 0.9 or frac_ex >= 0.9), cause)


@claim("C17", "Shuttle RMS: a spring that swings the arm booms through 90 degrees in 15 s with a 32,000 lb "
       "payload has k = 0.10, an order below the threshold", "k = 0.10",
       "within a factor 2 of 0.10 (partly: a factor 5); the wall and modulus are estimates")
def shuttle_arm_k(e: Evidence) -> Finding:
    k = e.shuttle_k
    return Finding({"k from public RMS data (examples.ShuttleArm)": k, "m_T": e.shuttle_m_T},
                   agree(0.05 <= k <= 0.2, 0.02 <= k <= 0.5),
                   lambda: Cause(Fault.MODEL, f"k = {k:.3g} from public arm data with an estimated wall and "
                                 "modulus (examples.ShuttleArm); the memo's data are not given"))


@claim("C18", "Rigid deployment time depends only on the two mass ratios (fig 7), and approaches pi/2 as m_R grows",
       "pi/2 for m_R -> inf", "within 0.03 of pi/2 at the largest m_R")
def rigid_time_limit(e: Evidence) -> Finding:
    top, tr = e.rigid.m_R[-1], e.rigid.tau_Dr
    return Finding({f"tau_Dr(m_R = {top:g}, m_T = {mt:g})": v[-1] for mt, v in tr.items()},
                   agree(all(abs(v[-1] - math.pi / 2) < 0.03 for v in tr.values())),
                   lambda: Cause(Fault.MODEL, f"a limit m_R -> inf, and the largest m_R computed is {top:g}: "
                                 "tau_Dr there " + ", ".join(f"{fmt(v[-1])} (m_T = {mt:g})" for mt, v in tr.items())))
