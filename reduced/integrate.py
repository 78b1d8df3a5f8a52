"""A compiled Dormand-Prince 8(5,3) integrator with the lock-up event, for every reduced level.

The method and its step control are those of Hairer, Norsett & Wanner (and of scipy's DOP853,
whose coefficient tables are used); the whole loop runs in numba, so one deployment costs
microseconds per step instead of a Python call per stage.  The lock-up instant is located to
round-off: the step that crosses theta = pi/2 is redone from its start with the step length
solved for (the RK step itself is the interpolant, as accurate as any accepted step).

Systems: the generated levels (reduced/_generated.py, 6 states, sid >= 0) and the ritz level
(reduced/ritz_equations.py, 2 (N + 2) states, sid = RITZ), all with the state layout
(theta, v, deflections..., their rates); one float array p carries each system's parameters.
numba's on-disk cache of this module is keyed on this file alone, but its machine code inlines
the right-hand sides of the modules it calls; ``_flush_if_callees_changed`` keeps their hash
beside the cache and empties it when they change.
"""
from __future__ import annotations

import hashlib
import math
from pathlib import Path

import numpy as np
from numba import njit
from scipy.integrate import DOP853 as _M

from . import ritz_equations
from ._generated import accel

# scipy's published DOP853 tables; K[12] = f(y_new) is evaluated directly, so A's row 12 is unused
_NS = _M.n_stages                 # 12 stages; K[12] = f(y_new) (FSAL); K[13:16] for dense output
_NX = _NS + 1 + len(_M.C_EXTRA)
_NP = _M.D.shape[0] + 3           # terms of the continuous extension
_A = np.zeros((_NX, _NX))
_A[:_NS, :_NS] = _M.A
_A[_NS + 1:] = _M.A_EXTRA
_B, _D, _E3, _E5 = (np.ascontiguousarray(x) for x in (_M.B, _M.D, _M.E3, _M.E5))

LOCKED, NO_LOCKUP, BLOW_UP, STEP_UNDERFLOW, TOO_MANY_STEPS, NOT_FINITE = range(6)
HALF_PI = math.pi / 2


@njit(cache=True)
def _solve3(e, out):
    """out = A^-1 b for the generated (A row major, b): elimination with partial pivoting."""
    a = np.empty((3, 3))
    b = np.empty(3)
    for i in range(3):
        b[i] = e[9 + i]
        for j in range(3):
            a[i, j] = e[3 * i + j]
    for c in range(3):
        p = c
        for r in range(c + 1, 3):
            if abs(a[r, c]) > abs(a[p, c]):
                p = r
        if p != c:
            for j in range(3):
                a[c, j], a[p, j] = a[p, j], a[c, j]
            b[c], b[p] = b[p], b[c]
        for r in range(c + 1, 3):
            f = a[r, c] / a[c, c]
            for j in range(c, 3):
                a[r, j] -= f * a[c, j]
            b[r] -= f * b[c]
    for r in range(2, -1, -1):
        s = b[r]
        for j in range(r + 1, 3):
            s -= a[r, j] * out[3 + j]
        out[3 + r] = s / a[r, r]


@njit(cache=True)
def _f(sid, y, p, out):
    """y' for system sid: a generated level (sid >= 0, p = k, zeta, m_T, m_R) or the ritz level
    (sid = ritz_equations.RITZ, p packed by ritz_equations.pack)."""
    if sid == ritz_equations.RITZ:
        ritz_equations.accel(y, p, out)
        return
    e = accel(sid, y, p[0], p[1], p[2], p[3])
    out[0], out[1], out[2] = y[3], y[4], y[5]
    _solve3(e, out)


@njit(cache=True)
def _too_large(y, w_max):
    """A deflection coordinate (w, or a modal amplitude: y[2 .. n/2 - 1]) beyond w_max."""
    for i in range(2, y.size // 2):
        if abs(y[i]) > w_max:
            return True
    return False


@njit(cache=True)
def _stages(sid, p, y, h, K, first, last):
    """Runge-Kutta stages first..last-1: K[s] = f(y + h sum_j A[s, j] K[j])."""
    n = y.size
    ys = np.empty(n)
    for s in range(first, last):
        for i in range(n):
            acc = 0.0
            for j in range(s):
                acc += _A[s, j] * K[j, i]
            ys[i] = y[i] + h * acc
        _f(sid, ys, p, K[s])


@njit(cache=True)
def _step(sid, p, t, y, f0, h, K, y_new):
    """One DOP853 step of length h from (t, y) with f0 = f(y); returns nothing, fills K, y_new."""
    n = y.size
    K[0, :] = f0
    _stages(sid, p, y, h, K, 1, _NS)
    for i in range(n):
        acc = 0.0
        for j in range(_NS):
            acc += _B[j] * K[j, i]
        y_new[i] = y[i] + h * acc


@njit(cache=True)
def _error_norm(K, h, y, y_new, rtol, atol):
    n = y.size
    e5 = 0.0
    e3 = 0.0
    for i in range(n):
        sc = atol + max(abs(y[i]), abs(y_new[i])) * rtol
        a5 = 0.0
        a3 = 0.0
        for j in range(_NS + 1):
            a5 += _E5[j] * K[j, i]
            a3 += _E3[j] * K[j, i]
        e5 += (a5 / sc) ** 2
        e3 += (a3 / sc) ** 2
    if e5 == 0.0 and e3 == 0.0:
        return 0.0
    return abs(h) * e5 / math.sqrt((e5 + 0.01 * e3) * n)


@njit(cache=True)
def _initial_step(sid, p, y0, f0, rtol, atol, t_bound):
    n = y0.size
    d0 = 0.0
    d1 = 0.0
    for i in range(n):
        sc = atol + abs(y0[i]) * rtol
        d0 += (y0[i] / sc) ** 2
        d1 += (f0[i] / sc) ** 2
    d0 = math.sqrt(d0 / n)
    d1 = math.sqrt(d1 / n)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, t_bound)
    y1 = y0 + h0 * f0
    f1 = np.empty(n)
    _f(sid, y1, p, f1)
    d2 = 0.0
    for i in range(n):
        d2 += ((f1[i] - f0[i]) / (atol + abs(y0[i]) * rtol)) ** 2
    d2 = math.sqrt(d2 / n) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / 8.0)
    return min(100 * h0, h1, t_bound)


@njit(cache=True)
def _dense(sid, p, y, y_new, h, K, F):
    """The 7th-order continuous extension of the step (Hairer's dense output, as in scipy)."""
    n = y.size
    _stages(sid, p, y, h, K, _NS + 1, _NX)
    for i in range(n):
        dy = y_new[i] - y[i]
        F[0, i] = dy
        F[1, i] = h * K[0, i] - dy
        F[2, i] = 2 * dy - h * (K[_NS, i] + K[0, i])
        for r in range(_NP - 3):
            acc = 0.0
            for j in range(_NX):
                acc += _D[r, j] * K[j, i]
            F[3 + r, i] = h * acc


@njit(cache=True)
def _first_crossing(y, y_new, F):
    """The smallest x in (1/4, 1/2, 3/4, 1) at which the step's continuous extension has
    theta >= pi/2, or 0: a ripple may cross pi/2 and come back inside one step."""
    for j in range(1, 4):
        x = 0.25 * j
        th = 0.0
        for r in range(_NP):                       # Horner in x and 1 - x, as ``dense``
            th += F[_NP - 1 - r, 0]
            th *= x if r % 2 == 0 else 1 - x
        if y[0] + th >= HALF_PI:
            return x
    return 1.0 if y_new[0] >= HALF_PI else 0.0


@njit(cache=True)
def _locate(sid, p, t, y, f0, h, K, y_out):
    """Step length x in (0, h] with theta(step(t, y, x)) = pi/2 (Illinois regula falsi).

    Returns (x, iterations, found); found is False when the step of length h itself stays below
    pi/2 (the continuous extension grazed it within the tolerance)."""
    a, fa = 0.0, y[0] - HALF_PI
    b = h
    _step(sid, p, t, y, f0, b, K, y_out)
    fb = y_out[0] - HALF_PI
    if fb < 0.0:
        return b, 1, False
    side = 0
    x = b
    iters = 2
    for _ in range(100):
        iters += 1
        x = (a * fb - b * fa) / (fb - fa)
        _step(sid, p, t, y, f0, x, K, y_out)
        fx = y_out[0] - HALF_PI
        if fx == 0.0 or abs(b - a) < 4e-16 * max(1.0, t + b):
            break
        if (fx > 0) == (fb > 0):
            b, fb = x, fx
            if side == -1:
                fa *= 0.5
            side = -1
        else:
            a, fa = x, fx
            if side == 1:
                fb *= 0.5
            side = 1
    _step(sid, p, t, y, f0, x, K, y_out)
    return x, iters, True


@njit(cache=True, nogil=True)
def _finite(y):
    for i in range(y.size):
        if not math.isfinite(y[i]):
            return False
    return True


@njit(cache=True, nogil=True)
def _doubled(ts, ys, Fs, m):
    """The step buffers at twice their length, the first m rows kept."""
    cap = 2 * ts.size
    ts2 = np.empty(cap)
    ys2 = np.empty((cap, ys.shape[1]))
    Fs2 = np.zeros((cap, Fs.shape[1], Fs.shape[2]))
    ts2[:m] = ts[:m]
    ys2[:m] = ys[:m]
    Fs2[:m] = Fs[:m]
    return ts2, ys2, Fs2


@njit(cache=True, nogil=True)   # the CLI waits for it in a thread that hears Ctrl-C (cli/commands.py)
def deploy_compiled(sid, p, y0, t0, rtol, atol, tau_max, w_max, max_steps, detect_lock=True):
    """Integrate from state y0 at t0 (rest: zeros at 0) to the lock-up event theta = pi/2, or
    (detect_lock False: the post-lock-up phase) to tau_max.

    Returns (status, ts, ys, Fs, n_rhs): accepted step points (the last is the event or the
    point where integration stopped), the states there, and each step's dense-output terms.
    """
    n = y0.size
    ts = np.empty(256)
    ys = np.empty((256, n))
    Fs = np.zeros((256, _NP, n))
    y = y0.copy()
    f0 = np.empty(n)
    _f(sid, y, p, f0)
    t = t0
    ts[0] = t
    ys[0] = y
    m = 1
    K = np.empty((_NX, n))
    y_new = np.empty(n)
    h = _initial_step(sid, p, y, f0, rtol, atol, tau_max - t0)
    n_rhs = 2
    status = NO_LOCKUP
    for _ in range(max_steps):
        if t + h > tau_max:
            h = tau_max - t
        if h < 10.0 * np.finfo(np.float64).eps * max(1.0, abs(t)):
            status = STEP_UNDERFLOW
            break
        _step(sid, p, t, y, f0, h, K, y_new)
        _f(sid, y_new, p, K[_NS])
        n_rhs += _NS
        err = _error_norm(K, h, y, y_new, rtol, atol)
        if not math.isfinite(err):
            h *= 0.2
            continue
        if err > 1.0:
            h *= max(0.2, 0.9 * err ** (-1.0 / 8.0))
            continue
        if not _finite(y_new):
            status = NOT_FINITE
            break
        if m == ts.size:
            ts, ys, Fs = _doubled(ts, ys, Fs, m)
        F = Fs[m - 1]
        _dense(sid, p, y, y_new, h, K, F)
        n_rhs += _NX - _NS - 1
        x_hit = _first_crossing(y, y_new, F) if detect_lock else 0.0
        if x_hit > 0.0:
            h_hit, iters, found = _locate(sid, p, t, y, f0, h * x_hit, K, y_new)
            n_rhs += iters * (_NS - 1)
            if not found:                              # grazed within tolerance: the full step again
                _step(sid, p, t, y, f0, h, K, y_new)
                n_rhs += _NS - 1
            else:
                h = h_hit
                status = LOCKED
            _f(sid, y_new, p, K[_NS])
            _dense(sid, p, y, y_new, h, K, F)
            n_rhs += _NX - _NS
        t = t + h
        y[:] = y_new
        f0[:] = K[_NS]
        ts[m] = t
        ys[m] = y
        m += 1
        if status == LOCKED:
            break
        if _too_large(y, w_max):
            status = BLOW_UP
            break
        if t >= tau_max:
            break
        h *= 10.0 if err == 0.0 else min(10.0, 0.9 * err ** (-1.0 / 8.0))
    else:
        status = TOO_MANY_STEPS
    return status, ts[:m].copy(), ys[:m].copy(), Fs[:m].copy(), n_rhs


def dense(ts, ys, Fs, tau):
    """The integrator's continuous extension at tau (ascending, in [ts[0], ts[-1]]): shape (6, len)."""
    if len(ts) == 1:
        return np.repeat(ys[:1], len(tau), axis=0).T
    i = np.clip(np.searchsorted(ts, tau, side="right") - 1, 0, len(ts) - 2)
    x = ((tau - ts[i]) / (ts[i + 1] - ts[i]))[:, None]
    y = np.zeros((len(tau), ys.shape[1]))
    for r, F in enumerate(Fs[i].transpose(1, 0, 2)[::-1]):   # Horner in x and 1 - x, as scipy
        y += F
        y *= x if r % 2 == 0 else 1 - x
    return (y + ys[i]).T


def _flush_if_callees_changed() -> None:
    """Empty this module's numba cache when _generated.py or ritz_equations.py changed since it was
    written: numba checks only this file's time stamp, so an edit of the right-hand sides would
    otherwise run the stale machine code."""
    here = Path(__file__).parent
    digest = hashlib.sha256(b"".join((here / f).read_bytes() for f in ("_generated.py", "ritz_equations.py")))
    dispatchers = [f for f in globals().values() if getattr(f, "_cache", None) is not None
                   and getattr(getattr(f, "py_func", None), "__module__", None) == __name__]
    if dispatchers:
        flush_stale(dispatchers, Path(dispatchers[0]._cache.cache_path) / "integrate.callees.sha256",
                    digest.hexdigest())


def flush_stale(dispatchers, stamp: Path, digest: str) -> bool:
    """Flush the dispatchers' disk caches unless ``stamp`` holds ``digest``; then write it.
    True when they were flushed."""
    try:
        if stamp.read_text() == digest:
            return False
    except OSError:
        pass
    for f in dispatchers:
        f._cache.flush()
    try:
        stamp.write_text(digest)
    except OSError:           # a read-only cache folder: numba does not write there either
        pass
    return True


_flush_if_callees_changed()
