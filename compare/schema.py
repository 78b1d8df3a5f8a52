"""The result schema as code: what every engine's Deployment must satisfy (docs/schema.md).

``violations(result, case)`` lists every rule a result breaks, as typed records naming the
field; ``checked(engine_name, case, result)`` is what
compare and sweep run on each engine's result: a result that breaks the schema becomes a FAILED
result (Failure.INVALID_RESULT) whose reason names the engine and the first broken fields, so a
bad result never travels on to fail deep inside the matching or a table.

The rules (each one a line of docs/schema.md):

- the result is a boomdeploy.Deployment of the case it was asked for, status a Status, reason text;
- LOCKED: tau_D, w_lock, theta_dot_lock, v_lock finite, tau_D > 0, theta_dot_lock > 0 (theta rises
  through pi/2), histories present; a FAILED result carries its Failure (None otherwise);
- histories: 1-D arrays of one length >= 2, finite, tau strictly increasing from 0, theta(0) = 0
  (from rest); on lock-up the last sample is the lock-up instant (tau = tau_D, theta = pi/2,
  v = v_lock, w = w_lock) and no earlier sample has theta above pi/2 (tau_D is the first
  passage); a fixed hub (m_R = inf) has v = 0 throughout;
- post_lock only on lock-up (an engine without a post-lock-up phase may leave it out when asked;
  certification then judges M_R_peak as missing): tau from tau_D over the window, finite,
  M_R_peak >= max |M_R| of the samples (an engine may locate the peak between samples) and at
  most MAX_PEAK_GAP above it;
- errors: None or Errors with every value nan or >= 0; warnings: a tuple of Caveat.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..case import Case
from ..result import Caveat, Deployment, Errors, Failure, Histories, PostLock, Status


def _shown(x) -> str:
    """x in a message: a number as the shortest text that reads back as it (numpy scalars' repr
    reads np.float64(...)), anything else as its repr."""
    if isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, (bool, np.bool_)):
        return repr(float(x) + 0.0)
    return repr(x)


TOL_TAU = 1e-9        # |tau[-1] - tau_D| / max(1, tau_D): the last sample is the lock-up instant
TOL_THETA = 1e-6      # |theta(tau_D) - pi/2| and theta above pi/2 before it [rad]
TOL_STATE = 1e-9      # |v[-1] - v_lock|, |w[-1] - w_lock| and |v| of a fixed hub, over L
TOL_PEAK = 1e-6       # relative: M_R_peak >= max |M_R| (1 - TOL_PEAK)
MAX_PEAK_GAP = 0.05   # relative: M_R_peak <= max |M_R| (1 + gap), the samples must resolve the peak
SIGNALS = ("tau", "theta", "v", "w")


@dataclass(frozen=True)
class Violation:
    """One broken rule: the field (dotted, e.g. "histories.tau") and what is wrong with it."""

    field: str
    message: str

    def __str__(self) -> str:
        return f"{self.field}: {self.message}"


def violations(result, case: Case) -> tuple[Violation, ...]:
    """Every schema rule ``result`` breaks for ``case`` (empty: a valid result)."""
    if not isinstance(result, Deployment):
        return (Violation("result", f"is {_what(result)}, not a boomdeploy.Deployment"),)
    out: list[Violation] = []
    bad = lambda f, m: out.append(Violation(f, m))  # noqa: E731
    if result.case != case:
        bad("case", f"is {result.case}, the engine was asked for {case}")
    if not isinstance(result.status, Status):
        bad("status", f"is {result.status!r}, not a boomdeploy.Status")
        return tuple(out)
    if not isinstance(result.reason, str) or not result.reason.strip():
        bad("reason", "must be a sentence for people (non-empty text)")
    if result.failure is not None and not isinstance(result.failure, Failure):
        bad("failure", f"is {result.failure!r}, not a boomdeploy.Failure")
    elif result.status is Status.FAILED and result.failure is None:
        bad("failure", "a FAILED result must say why (a boomdeploy.Failure member)")
    elif result.status is not Status.FAILED and result.failure is not None:
        bad("failure", f"is {result.failure.name} on a {result.status.value} result (only FAILED ones fail)")
    locked = result.status is Status.LOCKED
    if locked:
        for name in ("tau_D", "w_lock", "theta_dot_lock", "v_lock"):
            x = getattr(result, name)
            if not _finite(x):
                bad(name, f"must be a finite number on lock-up, got {_shown(x)}")
        if _finite(result.tau_D) and result.tau_D <= 0:
            bad("tau_D", f"must be > 0, got {result.tau_D}")
        if _finite(result.theta_dot_lock) and result.theta_dot_lock <= 0:
            bad("theta_dot_lock", f"must be > 0 (theta rises through pi/2 at lock-up), got {result.theta_dot_lock}"
                " - a wrong sign of theta or of the time base?")
        if result.histories is None:
            bad("histories", "are required on lock-up (tau from 0 to tau_D)")
    if result.histories is not None:
        out += _histories(result, case, locked)
    if result.post_lock is not None:
        out += _post_lock(result)
    if result.errors is not None:
        if not isinstance(result.errors, Errors):
            bad("errors", f"is {_what(result.errors)}, not a boomdeploy.Errors")
        else:
            for name, x in result.errors.as_dict().items():
                if name != "method" and x is not None and not x >= 0:
                    bad(f"errors.{name}", f"must be nan (not estimated) or >= 0, got {x}")
    if not isinstance(result.warnings, tuple) or not all(isinstance(w, Caveat) for w in result.warnings):
        bad("warnings", "must be a tuple of boomdeploy.Caveat")
    if not isinstance(result.info, dict):
        bad("info", f"must be a dict, got {_what(result.info)}")
    return tuple(out)


def _histories(result: Deployment, case: Case, locked: bool) -> list[Violation]:
    h = result.histories
    if not isinstance(h, Histories):
        return [Violation("histories", f"is {_what(h)}, not a boomdeploy.Histories")]
    out: list[Violation] = []
    arrays = {}
    for name in SIGNALS:
        try:
            a = np.asarray(getattr(h, name), dtype=float)
        except (TypeError, ValueError):
            out.append(Violation(f"histories.{name}", "is not an array of numbers"))
            continue
        if a.ndim != 1 or a.size < 2:
            out.append(Violation(f"histories.{name}", f"must be a 1-D array of >= 2 samples, got shape {a.shape}"))
            continue
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            out.append(Violation(f"histories.{name}", f"is not finite at index {bad[0]} ({a[bad[0]]})"))
        arrays[name] = a
    if out:
        return out
    n = {a.size for a in arrays.values()}
    if len(n) > 1:
        return [Violation("histories", "tau, theta, v, w must have one length, got "
                          + ", ".join(f"{k} {a.size}" for k, a in arrays.items()))]
    tau, theta, v, w = (arrays[k] for k in SIGNALS)
    step = np.diff(tau)
    if np.any(step <= 0):
        i = int(np.flatnonzero(step <= 0)[0])
        out.append(Violation("histories.tau", f"must increase strictly: tau[{i + 1}] = {_shown(tau[i + 1])} after "
                             f"tau[{i}] = {_shown(tau[i])} (a repeated or reversed sample)"))
    if abs(tau[0]) > TOL_TAU:
        out.append(Violation("histories.tau", f"must start at 0 (deployment from rest), starts at {_shown(tau[0])}"))
    if abs(theta[0]) > TOL_THETA:
        out.append(Violation("histories.theta", f"must start at 0 (the stowed boom along +y), starts at {_shown(theta[0])}"))
    if case.fixed_hub and np.max(np.abs(v)) > TOL_STATE:
        out.append(Violation("histories.v", f"must be 0 on a fixed hub (m_R = inf), max |v| = {np.max(np.abs(v)):.3g}"))
    if locked and _finite(result.tau_D):
        if abs(tau[-1] - result.tau_D) > TOL_TAU * max(1.0, result.tau_D):
            out.append(Violation("histories.tau", f"must end at tau_D = {_shown(result.tau_D)} (the lock-up instant), "
                                 f"ends at {_shown(tau[-1])}"))
        if abs(theta[-1] - math.pi / 2) > TOL_THETA:
            out.append(Violation("histories.theta", f"must end at pi/2 (lock-up), ends at {_shown(theta[-1])}"
                                 + (" (theta of the wrong sign? it rises from 0 to +pi/2)"
                                    if abs(theta[-1] + math.pi / 2) <= TOL_THETA else "")))
        early = np.flatnonzero(theta[:-1] > math.pi / 2 + TOL_THETA)
        if early.size:
            out.append(Violation("tau_D", f"is not the first passage: theta = {theta[early[0]]:.6g} > pi/2 already at "
                                 f"tau = {tau[early[0]]:.6g}"))
        for name, x in (("v", result.v_lock), ("w", result.w_lock)):
            last = arrays[name][-1]
            if _finite(x) and abs(last - x) > TOL_STATE * max(1.0, abs(x)) + TOL_STATE:
                out.append(Violation(f"{name}_lock", f"= {_shown(x)} differs from the last sample of "
                                               f"histories.{name}, {_shown(last)}"))
    return out


def _post_lock(result: Deployment) -> list[Violation]:
    p = result.post_lock
    if result.status is not Status.LOCKED:
        return [Violation("post_lock", "only a locked result has a post-lock-up phase, this one is "
                          f"{result.status.value}")]
    if not isinstance(p, PostLock):
        return [Violation("post_lock", f"is {_what(p)}, not a boomdeploy.PostLock")]
    tau, M = np.asarray(p.tau, dtype=float), np.asarray(p.M_R, dtype=float)
    if tau.ndim != 1 or tau.shape != M.shape or tau.size < 2:
        return [Violation("post_lock", f"tau and M_R must be 1-D of one length >= 2, got {tau.shape}, {M.shape}")]
    out = []
    if not (np.all(np.isfinite(tau)) and np.all(np.isfinite(M))):
        return [Violation("post_lock.M_R", "tau and M_R must be finite")]
    if np.any(np.diff(tau) <= 0):
        out.append(Violation("post_lock.tau", "must increase strictly"))
    if not (_finite(p.window) and p.window > 0):
        out.append(Violation("post_lock.window", f"must be > 0, got {_shown(p.window)}"))
    elif _finite(result.tau_D):
        scale = max(1.0, result.tau_D + p.window)
        if abs(tau[0] - result.tau_D) > 1e-6 * scale or abs(tau[-1] - result.tau_D - p.window) > 1e-3 * p.window:
            out.append(Violation("post_lock.tau", f"must run from tau_D = {result.tau_D:.6g} over the window "
                                 f"{p.window:.6g}, runs from {tau[0]:.6g} to {tau[-1]:.6g}"))
    peak, sampled = p.M_R_peak, float(np.max(np.abs(M)))
    if not _finite(peak) or peak < sampled * (1 - TOL_PEAK):
        out.append(Violation("post_lock.M_R_peak", f"= {_shown(peak)} must be finite and >= max |M_R| = {sampled:.6g}"))
    elif peak > sampled * (1 + MAX_PEAK_GAP) + 1e-12:
        out.append(Violation("post_lock.M_R_peak", f"= {peak:.6g} is far above the sampled max |M_R| = {sampled:.6g}: "
                             "the samples do not resolve the peak (or its sign/units differ)"))
    return out


def checked(engine_name: str, case: Case, result) -> Deployment:
    """``result`` when it keeps the schema (its ``model`` set to the engine's name), else a FAILED
    result that names the engine and the fields.

    The invalid result's parts are dropped (they are what broke the rules), its reason is kept
    in the message; the engine's info is kept when it is a dict."""
    found = violations(result, case)
    if not found:
        if result.model != engine_name:     # tables name the engine as the caller named it
            return replace(result, model=engine_name, info={**result.info, "engine_model": result.model})
        return result
    shown = "; ".join(str(v) for v in found[:4]) + (f"; and {len(found) - 4} more" if len(found) > 4 else "")
    info = {"violations": [{"field": v.field, "message": v.message} for v in found]}
    if isinstance(result, Deployment):
        if isinstance(result.info, dict):
            info = {**result.info, **info}
        if isinstance(result.reason, str):
            info["engine_reason"] = result.reason
    return Deployment(case, engine_name, Status.FAILED,
                      f"engine {engine_name!r} broke the result schema: {shown}",
                      failure=Failure.INVALID_RESULT, info=info)


def _finite(x) -> bool:
    try:
        return isinstance(x, (int, float, np.floating, np.integer)) and not isinstance(x, bool) and math.isfinite(x)
    except TypeError:
        return False


def _what(x) -> str:
    return "None" if x is None else f"a {type(x).__name__}"

