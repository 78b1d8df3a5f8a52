"""Claims C11-C13: how close the one-mode levels come to the exact (Exudyn) deployment, below the
threshold (tau_D) and above it (w/L at lock-up)."""
from __future__ import annotations

import math

import numpy as np

from .evidence import Evidence, fragile_text
from .verdict import Cause, Fault, Finding, agree, claim, combine, fmt, worst

BELOW = 0.5
"""The k up to which the claims on deployment below the threshold are read."""


def exudyn_part(e: Evidence, k, size, what) -> tuple[Fault, str]:
    """(fault, evidence) of an Exudyn tau_D departure ``size`` at ``k``: the mesh's if its
    discretisations spread by half of it or more there, the physics' otherwise."""
    d = e.deployments
    s = float(d.exudyn_tau_D.spread[list(d.k).index(k)])
    if not s < size / 2:
        return Fault.MODEL, f"{what} at k = {k:.3g}, but its discretisations spread by {s:.3g} there"
    return Fault.MEMO, f"{what} at k = {k:.3g}, its discretisations within {s:.3g} there"


@claim("C11", "Below the threshold the deployment time is close to the rigid boom's (pi/2), whatever the "
       "nonlinear terms", "close to pi/2", "max |tau_D - pi/2| / (pi/2) < 5 % over k <= 0.5 for linear, f4, Exudyn")
def rigid_time_below_threshold(e: Evidence) -> Finding:
    d = e.deployments
    below = d.k <= BELOW
    kb = d.k[below]
    curves = {"linear": d.tau_D["linear"][below], "f4": d.tau_D["f4"][below],
              "exudyn": d.exudyn_tau_D.finest[below]}
    dev = {m: float(np.nanmax(np.abs(y - math.pi / 2)) / (math.pi / 2)) for m, y in curves.items()}

    def cause():
        parts = []
        for m, v in dev.items():
            if v < 0.05:
                continue
            k, x = worst(kb, curves[m] - math.pi / 2)
            parts.append(exudyn_part(e, k, abs(x), f"Exudyn's tau_D departs from pi/2 by {100 * v:.3g} %")
                         if m == "exudyn" else
                         (Fault.MEMO, f"{m}'s own equations depart from pi/2 by {100 * v:.3g} % at k = {k:.3g}"))
        return combine(parts, "the flexural ripple of theta (fig 4, one_mode_vs_full) makes the first passage "
                              "of pi/2 early or late by its amplitude, which grows with k")

    return Finding({f"max rel. deviation, k <= 0.5, {m}": v for m, v in dev.items()},
                   agree(all(v < 0.05 for v in dev.values()), all(v < 0.1 for v in dev.values())), cause,
                   fragile_text(d.fragile, ["linear", "f4", "exudyn"], lambda k: k <= BELOW))


@claim("C12", "The linear solution produces accurate deployment times (against the exact solution), and f4 "
       "follows the exact solution closely", "close",
       "max |difference| below the threshold (k <= 0.5) < 0.05 (partly < 0.1); the differences above it are "
       "shown too")
def one_mode_deployment_times(e: Evidence) -> Finding:
    d = e.deployments
    below = d.k <= BELOW
    kb, ex = d.k[below], d.exudyn_tau_D.finest
    err = {m: float(np.nanmax(np.abs(d.tau_D[m][below] - ex[below]))) for m in ("linear", "f4")}

    def cause():
        parts = []
        for m, x in err.items():
            if x >= 0.05:
                k, _ = worst(kb, d.tau_D[m][below] - ex[below])
                parts.append(exudyn_part(e, k, x, f"{m}'s tau_D differs from Exudyn's by {x:.3g}"))
        return combine(parts, "the one-mode models' flexural ripple runs at another frequency than the full "
                              "model's (one_mode_vs_full), so their first passages of pi/2 differ by up to the "
                              "ripple's amplitude")

    return Finding({"max |tau_D - Exudyn|, k <= 0.5, linear": err["linear"], "f4": err["f4"],
                    "max over all k, linear": float(np.nanmax(np.abs(d.tau_D["linear"] - ex))),
                    "max over all k, f4": float(np.nanmax(np.abs(d.tau_D["f4"] - ex)))},
                   agree(max(err.values()) < 0.05, max(err.values()) < 0.1), cause,
                   fragile_text(d.fragile, ["linear", "f4", "exudyn"]))


@claim("C13", "Above the threshold f4's tip deflection is much closer to the exact one than the linear "
       "solution's", "f4 closer",
       "at the largest k: f4's error < half the linear one (partly: smaller); the maxima over the grid sit where "
       "the models' thresholds differ")
def f4_deflection_above_threshold(e: Evidence) -> Finding:
    d = e.deployments
    ks, wl, big = d.k, d.w_lock, e.limits.large_k
    ex_w = np.abs(d.exudyn_w_lock.finest)
    f4_err, lin_err = abs(abs(wl["f4"][-1]) - ex_w[-1]), abs(abs(wl["linear"][-1]) - ex_w[-1])
    f4_w, lin_w = abs(e.limits("f4").w_lock), abs(e.limits("linear").w_lock)

    def cause():
        e4, el = abs(f4_w - 1), abs(lin_w - 1)      # against the exact limit w -> L (C6), at k = large_k
        if e4 < 0.5 * el:
            return Cause(Fault.MODEL, f"at the largest k computed ({ks[-1]:g}) Exudyn's |w/L| = {fmt(ex_w[-1])} "
                         f"is short of its limit 1; against that limit (f4 {fmt(f4_w)}, linear {fmt(lin_w)} at "
                         f"k = {big:g}) the errors are {e4:.3g} and {el:.3g}, f4's {e4 / el:.2f} of linear's")
        return Cause(Fault.MEMO, f"f4's error {fmt(f4_err)} against linear's {fmt(lin_err)} at k = {ks[-1]:g}, "
                     f"and {e4:.3g} against {el:.3g} in the limit")

    return Finding({f"| |w| f4 - |w| Exudyn | at k = {ks[-1]:g}": f4_err, "linear": lin_err,
                    "max over the grid, f4": float(np.nanmax(np.abs(np.abs(wl["f4"]) - ex_w))),
                    "max over the grid, linear": float(np.nanmax(np.abs(np.abs(wl["linear"]) - ex_w)))},
                   agree(f4_err < 0.5 * lin_err, f4_err < lin_err), cause,
                   fragile_text(d.fragile, ["linear", "f4", "exudyn"]))
