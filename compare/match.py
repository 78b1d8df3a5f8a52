"""Matched histories and the error metrics of a pair of engines on one case.

Both results are resampled onto one uniform tau grid from 0 to the earlier lock-up (or the
earlier end of a history that never locked) with a cubic spline, which is exact for cubic
signals and converges as h^4 on smooth ones; the engines' own grids are much finer than the
motions they resolve.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from ..result import Deployment, Histories

SIGNALS = ("theta", "v", "w")


def resample(h: Histories, tau: np.ndarray) -> dict[str, np.ndarray]:
    """theta, v/L, w/L of a history at the times tau (inside its range)."""
    if tau[0] < h.tau[0] - 1e-12 or tau[-1] > h.tau[-1] + 1e-12:
        raise ValueError(f"tau grid [{tau[0]}, {tau[-1]}] outside the history [{h.tau[0]}, {h.tau[-1]}]")
    return {name: CubicSpline(h.tau, getattr(h, name))(tau) for name in SIGNALS}


@dataclass(frozen=True, eq=False)
class Matched:
    tau: np.ndarray
    a: dict
    b: dict


def matched(a: Deployment, b: Deployment, n_points: int = 2001) -> Matched:
    """Both histories on one tau grid up to the earlier end."""
    if a.histories is None or b.histories is None:
        raise ValueError("both results need histories")
    end = min(a.histories.tau[-1], b.histories.tau[-1])
    tau = np.linspace(0.0, end, n_points)
    return Matched(tau, resample(a.histories, tau), resample(b.histories, tau))


def _diff(x: float, y: float) -> float:
    return x - y if math.isfinite(x) and math.isfinite(y) else math.nan


def pair_errors(a: Deployment, b: Deployment, n_points: int = 2001) -> dict:
    """Error metrics of ``a`` against ``b``: max abs and RMS of theta, v/L, w/L over the matched
    window, the differences in tau_D, w_lock and the peak root moment (nan where absent), the sum
    of both engines' error bars of each (``bars_<q>``), and both engines' warnings."""
    row = {"model": a.model, "against": b.model, "status": a.status.value, "against_status": b.status.value}
    if a.histories is not None and b.histories is not None:
        m = matched(a, b, n_points)
        row["tau_end"] = float(m.tau[-1])
        for name in SIGNALS:
            e = m.a[name] - m.b[name]
            row[f"{name}_max_abs"] = float(np.max(np.abs(e)))
            row[f"{name}_rms"] = float(np.sqrt(np.mean(e**2)))
    row["d_tau_D"] = _diff(a.tau_D, b.tau_D)
    row["d_w_lock"] = _diff(a.w_lock, b.w_lock)
    pa = a.post_lock.M_R_peak if a.post_lock else math.nan
    pb = b.post_lock.M_R_peak if b.post_lock else math.nan
    row["d_M_R_peak"] = _diff(pa, pb)
    # the two engines' error bars added: a difference within them is no disagreement
    for q in ("tau_D", "w_lock", "M_R_peak"):
        row[f"bars_{q}"] = _bar(a, q) + _bar(b, q)
    row["warnings"] = "; ".join(f"{r.model}: {w.kind.value}" for r in (a, b) for w in r.warnings)
    return row


def _bar(r: Deployment, q: str) -> float:
    """An engine's error bar of q (0 where it states none: its answer taken as exact)."""
    e = getattr(r.errors, q) if r.errors is not None else math.nan
    return float(e) if math.isfinite(e) else 0.0
