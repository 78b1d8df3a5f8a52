"""A small stand-in for the reference table (compare/reference.py, issue 11), for the tests only:
ReferenceCase rows made here from two Exudyn resolutions (the error bar is their difference)."""
from __future__ import annotations

import math

from boomdeploy import Case, Caveat, Concern, Errors
from boomdeploy.compare import get_engine
from boomdeploy.compare.reference import ReferenceCase


def make(name: str, case: Case, periods: float | None = 1.0, coarse="exudyn:n_el=8:dtau=2e-3",
         fine="exudyn:n_el=16:dtau=1e-3", fragile: bool = False) -> ReferenceCase:
    a, b = (get_engine(w, post_lock_periods=periods)(case) for w in (coarse, fine))
    values = {q: getattr(b, q) for q in ("tau_D", "w_lock", "theta_dot_lock", "v_lock")}
    values["M_R_peak"] = b.post_lock.M_R_peak if b.post_lock else math.nan
    va = {**{q: getattr(a, q) for q in ("tau_D", "w_lock", "theta_dot_lock", "v_lock")},
          "M_R_peak": a.post_lock.M_R_peak if a.post_lock else math.nan}
    errors = Errors(**{q: abs(values[q] - va[q]) for q in values}, method=f"|{fine} - {coarse}|")
    warnings = (Caveat(Concern.FRAGILE_PASSAGE, "stand-in: marked fragile"),) if fragile else ()
    return ReferenceCase(name, case, periods, b.status, errors=errors, warnings=warnings, histories=b.histories, **values)
