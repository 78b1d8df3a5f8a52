"""Matched histories and the error metrics of a pair of engines on one case.

Both results are resampled onto one uniform tau grid from 0 to the earlier lock-up (or the
earlier end of a history that never locked) with a cubic spline, which is exact for cubic
signals and converges as h^4 on smooth ones; the engines' own grids are much finer than the
motions they resolve.
"""
from __future__ import annotations

import dataclasses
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


@dataclass(frozen=True)
class PairErrors:
    """Errors of engine ``model`` against engine ``against`` on one case (nan where absent):
    max abs and RMS of theta [rad], v/L, w/L over the matched window [0, tau_end], and the
    differences (model - against) of tau_D, w_lock and the peak post-lock-up root moment; the sum
    of both engines' error bars of each (``bars_<q>``: a difference within them is no
    disagreement; nan where neither engine states one), and both engines' warnings."""

    model: str
    against: str
    status: str
    against_status: str
    tau_end: float = math.nan
    theta_max_abs: float = math.nan
    theta_rms: float = math.nan
    v_max_abs: float = math.nan
    v_rms: float = math.nan
    w_max_abs: float = math.nan
    w_rms: float = math.nan
    d_tau_D: float = math.nan
    d_w_lock: float = math.nan
    d_M_R_peak: float = math.nan
    bars_tau_D: float = math.nan
    bars_w_lock: float = math.nan
    bars_M_R_peak: float = math.nan
    warnings: str = ""

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


def to_frame(records, index: str | None = None):
    """A pandas DataFrame of typed records (each with ``as_dict()``) or of plain rows (the
    ``frames`` extra: ``pip install boomdeploy[frames]``)."""
    try:
        import pandas as pd
    except ImportError:
        raise ImportError("to_frame() needs pandas: pip install 'boomdeploy[frames]'") from None
    rows = [r.as_dict() if hasattr(r, "as_dict") else dict(r) for r in records]
    frame = pd.DataFrame(rows)
    return frame.set_index(index) if index is not None and not frame.empty else frame


def pair_errors(a: Deployment, b: Deployment, n_points: int = 2001) -> PairErrors:
    """Error metrics of ``a`` against ``b`` (PairErrors)."""
    found = {}
    if a.histories is not None and b.histories is not None:
        m = matched(a, b, n_points)
        found["tau_end"] = float(m.tau[-1])
        for name in SIGNALS:
            e = m.a[name] - m.b[name]
            found[f"{name}_max_abs"] = float(np.max(np.abs(e)))
            found[f"{name}_rms"] = float(np.sqrt(np.mean(e**2)))
    bars = {f"bars_{q}": _bars(a, b, q) for q in ("tau_D", "w_lock", "M_R_peak")}
    warnings = "; ".join(f"{r.model}: {w.kind.value}" for r in (a, b) for w in r.warnings)
    return PairErrors(model=a.model, against=b.model, status=a.status.value, against_status=b.status.value,
                      d_tau_D=_diff(a.tau_D, b.tau_D), d_w_lock=_diff(a.w_lock, b.w_lock),
                      d_M_R_peak=_diff(a.value("M_R_peak"), b.value("M_R_peak")), warnings=warnings, **bars, **found)


def _bars(a: Deployment, b: Deployment, q: str) -> float:
    """The two engines' error bars of q added (a difference within them is no disagreement); an
    engine that states none counts as exact beside one that does; nan where neither states one
    (0 would read as two exact answers)."""
    stated = [float(e) for r in (a, b) if r.errors is not None and math.isfinite(e := getattr(r.errors, q))]
    return sum(stated) if stated else math.nan
