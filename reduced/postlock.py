"""Post-lock-up phase: the locked boom as a linear Euler-Bernoulli beam (NASA TM-87617, eq 14).

After lock-up (theta = pi/2, boom along +x, transverse direction y) the memo solves

    W'''' + (k / H1) W_tautau = 0,        H1 = 1/3 + m_T,  s in [0, 1],  W = y-displacement / L   (14)

by modal superposition of the modes of a beam with a guided root carrying the half hub mass m_R
and a tip mass m_T.  Boundary conditions, derived from the momentum balance of the end masses
(the memo's printed shear conditions have the wrong sign and a spurious factor 1/2, see
docs/errata.md, E7):

    W'(0) = 0,   W'''(0) = -m_R (k/H1) W_tautau(0)     (hub: m_R v_tautau = -EI w'''(0))
    W''(1) = 0,  W'''(1) = +m_T (k/H1) W_tautau(1)     (tip: m_T w_tt(L) = +EI w'''(L))

and for a fixed hub (m_R = inf) the root is clamped, W(0) = W'(0) = 0.

Modes.  With W = phi(s) cos(omega tau), phi'''' = beta^4 phi, beta^4 = (k/H1) omega^2, so
omega_n = beta_n^2 sqrt(H1/k): the shapes and beta_n depend on the mass ratios only, k enters
only through the frequency scale.  The modes are orthonormal under the mass inner product

    <f, g> = int_0^1 f g ds + m_T f(1) g(1) + m_R f(0) g(0)      (no m_R term for a clamped root)

and int phi_n'' phi_m'' ds = beta_n^4 delta_nm.  For a free hub (finite m_R) the rigid translation
phi_0 = const (omega = 0) is part of the basis.

Energy and momentum, in units of mbar_B L^2 omega_p^2 and mbar_B L omega_p:

    E = 1/2 <W_tau, W_tau> + 1/2 (H1/k) int_0^1 W''^2 ds,       P_y = <W_tau, 1>

(the strain weight: (EI/L) / (mbar_B L^2 omega_p^2) = H1/k).  M_R = W''(0, tau) is the root
bending moment over EI/L.

Initial conditions at lock-up (tau = tau_D) are the material fields of the deployment model
(memo eqs 1, A5 at theta = pi/2):

    W(s, tau_D)     = v + w phi_dep(s),                          phi_dep = s^2 (3 - s) / 2
    W_tau(s, tau_D) = v_dot + w_dot phi_dep(s) - s (1 + u) theta_dot

The latch stops theta instantly but the velocity field is continuous; the -s theta_dot part
(rigid rotation) has a root slope that the guided root forbids, so the modal series of W''(0)
converges only algebraically (terms ~ 1/n^2, tail of the peak ~ 1/N; measured in the tests).

The memo's "rigid deployment, then flexible" variant (fig 9, dashed) is the LockState with
w = w_dot = u = 0 and the rigid-boom theta_dot, v, v_dot (``closed_form.rigid_lock`` gives them in
closed form for an undamped deployment, the ``rigid`` level for any).  Then W(., tau_D) = v is
uniform, W_tau(., tau_D) linear in s, neither depends on k, and M_R(tau) = sqrt(k) F(sqrt(H1/k)
(tau - tau_D)) with F independent of k: the peak root moment scales exactly as sqrt(k), as the memo
states.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from ..case import Case, ParameterError, real
from ..result import PostLock, check_periods

__all__ = ["LockState", "Modes", "modes", "post_lock", "DEFAULT_N_MODES"]

# Modes of the peak root moment.  The peak converges from below like C/N (the root-slope mismatch
# of the -s theta_dot initial velocity, see the module docstring; a free hub adds beating): the
# plain sum is 0.5 % low at N = 60 for m_T = 2, k = 0.2.  So without a given N the modes are chosen
# to a tolerance: N = 60, 120, 240 until the estimated error of the peak (see _estimate) is within
# MODAL_TOL of it (measured over m_T 0.25-5, m_R 0.5-inf: bench/convergence_postlock.py, errata E7).
MODAL_TOL = 1e-3
N_MODES_START = 60
N_MODES_MAX = 240
DEFAULT_N_MODES = None   # choose N to MODAL_TOL

_GL_POINTS = 16      # Gauss-Legendre points per panel
_PANEL_PHASE = 2.0   # panel width times beta_max: phi_n and exp(-beta s) resolved to round-off
_PEAK_PPP = 8        # fine-grid points per period of the highest mode kept, for the peak search
_PEAK_LOW = 12       # the lowest modes the peak search resolves over the whole window (_peak)


@dataclass(frozen=True)
class LockState:
    """Deployment state at the lock-up instant tau_D (all nondimensional: over L, per tau).

    theta_dot: root rate; v, v_dot: hub y-displacement and velocity (zero for a fixed hub);
    w, w_dot: tip deflection of the one-mode shape W = w s^2 (3 - s)/2 (memo eq 1);
    u: axial tip displacement (u = -(3/5) w^2 at the inextensible level, eq 2; 0 otherwise).
    """

    tau_D: float
    theta_dot: float
    v: float = 0.0
    v_dot: float = 0.0
    w: float = 0.0
    w_dot: float = 0.0
    u: float = 0.0

    def __post_init__(self):
        for name in ("tau_D", "theta_dot", "v", "v_dot", "w", "w_dot", "u"):
            object.__setattr__(self, name, real(name, getattr(self, name)))

    @classmethod
    def rigid(cls, tau_D, theta_dot, v=0.0, v_dot=0.0) -> "LockState":
        """The memo's fig 9 dashed variant: rigid during deployment (w = w_dot = u = 0)."""
        return cls(tau_D=tau_D, theta_dot=theta_dot, v=v, v_dot=v_dot)

    def displacement(self, s):
        """W(s, tau_D) = v + w phi_dep(s)."""
        return self.v + self.w * _phi_dep(np.asarray(s, dtype=float))

    def velocity(self, s):
        """W_tau(s, tau_D) = v_dot + w_dot phi_dep(s) - s (1 + u) theta_dot (y-velocity of point s)."""
        s = np.asarray(s, dtype=float)
        return self.v_dot + self.w_dot * _phi_dep(s) - s * (1.0 + self.u) * self.theta_dot


def _phi_dep(s):
    return 0.5 * s * s * (3.0 - s)


# Modes.  phi(s) = A cos(b s) + B sin(b s) + C exp(-b s) + D exp(-b (1 - s)): the growing cosh/sinh are
# replaced by the two decaying exponentials so every basis function is bounded by 1 on [0, 1];
# with derivatives scaled by b^-j and the shear rows by 1/(1 + |mu| b) the 4x4 boundary matrix has
# O(1) entries and a determinant that stays O(1) between its zeros for any b (no overflow, no
# cancellation), which makes a sign-change scan + brentq reliable up to hundreds of modes.


def _basis(b, s, j):
    """Basis functions' j-th derivative over b^j at s: array (..., 4) for b, s broadcastable."""
    bs = b * s
    c, sn = np.cos(bs), np.sin(bs)
    e0, e1 = np.exp(-bs), np.exp(-b * (1.0 - s))
    sgn = -1.0 if j % 2 else 1.0
    trig = [(c, sn), (-sn, c), (-c, -sn), (sn, -c)][j % 4]
    return np.stack([trig[0], trig[1], sgn * e0, e1], axis=-1)


def _bc_matrix(b, mu_R, mu_T):
    """Scaled boundary matrix (..., 4, 4) of the end conditions for end masses mu_R, mu_T.

    Eigen form of the BCs: phi'(0) = 0, phi'''(0) = +mu_R b^4 phi(0) (mu_R = inf: phi(0) = 0),
    phi''(1) = 0, phi'''(1) = -mu_T b^4 phi(1).  mu may be negative (used only to evaluate the
    memo's printed BCs, which amount to end masses -m_R/2 and -m_T/2).
    """
    b = np.asarray(b, dtype=float)
    rows = []
    if math.isinf(mu_R):
        rows.append(_basis(b, 0.0, 0))
    else:
        rows.append((_basis(b, 0.0, 3) - (mu_R * b)[..., None] * _basis(b, 0.0, 0))
                    / (1.0 + abs(mu_R) * b)[..., None])
    rows.append(_basis(b, 0.0, 1))
    rows.append(_basis(b, 1.0, 2))
    rows.append((_basis(b, 1.0, 3) + (mu_T * b)[..., None] * _basis(b, 1.0, 0))
                / (1.0 + abs(mu_T) * b)[..., None])
    return np.stack(rows, axis=-2)


def _char(b, mu_R, mu_T):
    return np.linalg.det(_bc_matrix(b, mu_R, mu_T))


def _betas(mu_R, mu_T, n, step=0.01):
    """First n positive roots b of the characteristic determinant (flexible modes only).

    Every zero at b > 0 is an eigenvalue (the basis is independent for b > 0) and the eigenvalues
    of this self-adjoint problem are simple, so sign changes on a grid finer than the root spacing
    (>= ~1 here; asymptotically pi) find all of them.
    """
    roots: list[float] = []
    lo = 1e-6
    while len(roots) < n:
        hi = lo + (n - len(roots) + 2) * math.pi + 2.0
        grid = np.arange(lo, hi + step, step)
        d = _char(grid, mu_R, mu_T)
        for i in np.nonzero(np.sign(d[:-1]) * np.sign(d[1:]) <= 0)[0]:
            if d[i] == 0.0:
                r = float(grid[i])
            elif d[i + 1] == 0.0:
                continue                      # taken as grid[i] of the next interval
            else:
                r = brentq(lambda x: float(_char(np.array(x), mu_R, mu_T)), grid[i], grid[i + 1],
                           xtol=1e-14, rtol=1e-15)
            if not roots or r > roots[-1] + 1e-9:
                roots.append(r)
        lo = float(grid[-1])
    return np.array(roots[:n])


def quadrature(b_max):
    """Composite Gauss-Legendre nodes/weights on [0, 1], panels fine enough for b_max."""
    n_pan = max(8, int(math.ceil(b_max / _PANEL_PHASE)))
    x, w = np.polynomial.legendre.leggauss(_GL_POINTS)
    edges = np.linspace(0.0, 1.0, n_pan + 1)
    h = np.diff(edges)
    s = (edges[:-1, None] + 0.5 * h[:, None] * (x[None, :] + 1.0)).ravel()
    wt = (0.5 * h[:, None] * w[None, :]).ravel()
    return s, wt


@dataclass(frozen=True, eq=False)
class Modes:
    """Normalised modes of the locked boom (eq 14 with the derived BCs).

    beta:  (n,) wavenumbers, phi'''' = beta^4 phi (beta = 0 for the rigid translation)
    omega: (n,) nondimensional frequencies on tau, omega = beta^2 sqrt(H1/k)
    coef:  (n, 4) coefficients of cos, sin, exp(-beta s), exp(-beta (1 - s)), normalised so that
           <phi_i, phi_j> = delta_ij under the mass inner product, sign with phi(1) >= 0
    n_rigid: 1 if the rigid translation (omega = 0) is row 0 (finite m_R), else 0
    """

    case: Case
    beta: np.ndarray
    omega: np.ndarray
    coef: np.ndarray
    n_rigid: int

    @property
    def n_flexible(self) -> int:
        return len(self.beta) - self.n_rigid

    @property
    def omega_1(self) -> float:
        """First flexible frequency."""
        return float(self.omega[self.n_rigid])

    def derivative(self, s, j=0):
        """j-th s-derivative of every mode at s: array (n_modes_total, len(s))."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        B = _basis(self.beta[:, None], s[None, :], j)          # (n, m, 4)
        return np.einsum("nmk,nk->nm", B, self.coef) * (self.beta ** j)[:, None]

    def shape(self, s):
        """phi_n(s), array (n_modes_total, len(s))."""
        return self.derivative(s, 0)

    def curvature(self, s):
        """phi_n''(s), array (n_modes_total, len(s))."""
        return self.derivative(s, 2)

    def inner(self, f_q, f0, f1, g_q, g0, g1, weights):
        """Mass inner product from values at quadrature nodes and at s = 0, 1 (last axis: nodes)."""
        out = np.tensordot(f_q * g_q, weights, axes=([-1], [0])) + self.case.m_T * f1 * g1
        if not self.case.fixed_hub:
            out = out + self.case.m_R * f0 * g0
        return out


def modes(case: Case, n_modes: int) -> Modes:
    """The first n_modes flexible modes (plus the rigid translation when the hub is free)."""
    n_modes = int(n_modes)
    if n_modes < 1:
        raise ParameterError(f"n_modes must be >= 1, got {n_modes}")
    b, coef, n_rigid = _shapes(case.m_R, case.m_T, n_modes)
    omega = b * b * math.sqrt(case.H1 / case.k)
    omega.setflags(write=False)
    return Modes(case, b, omega, coef, n_rigid)


@lru_cache(maxsize=64)
def _shapes(m_R: float, m_T: float, n_modes: int):
    """beta and the normalised coefficients: they depend on the mass ratios only (k scales omega),
    so a sweep over k finds the roots once."""
    case = Case(1.0, m_T=m_T, m_R=m_R)          # k plays no part in the shapes
    b = _betas(m_R, m_T, n_modes)
    # null vector of the boundary matrix: right singular vector of the smallest singular value
    _, _, vh = np.linalg.svd(_bc_matrix(b, m_R, m_T))
    coef = vh[:, -1, :]
    if not case.fixed_hub:
        b = np.concatenate([[0.0], b])
        coef = np.vstack([[1.0, 0.0, 0.0, 0.0], coef])   # cos(0 s) = 1: uniform translation
    n_rigid = 0 if case.fixed_hub else 1
    raw = Modes(case, b, np.zeros_like(b), coef, n_rigid)
    s_q, w_q = quadrature(b[-1])
    phi_q, phi_0, phi_1 = raw.shape(s_q), raw.shape(0.0)[:, 0], raw.shape(1.0)[:, 0]
    norm = np.sqrt(raw.inner(phi_q, phi_0, phi_1, phi_q, phi_0, phi_1, w_q))
    sign = np.where(phi_1 < 0.0, -1.0, 1.0)
    coef = coef * (sign / norm)[:, None]
    for a in (b, coef):
        a.setflags(write=False)
    return b, coef, n_rigid


# --------------------------------------------------------------------------------------------
# Response


@dataclass(frozen=True, eq=False)
class ModalResponse:
    """Free vibration from a lock state: q_n(t) = a_n cos(omega_n t) + c_n sin(omega_n t)/omega_n,
    t = tau - tau_D (the rigid mode: a_0 + c_0 t).  a = <W0, phi_n>, c = <V0, phi_n>."""

    modes: Modes
    tau_D: float
    a: np.ndarray
    c: np.ndarray

    def q(self, tau):
        """Modal coordinates and their rates, arrays (n_modes_total, len(tau))."""
        t = np.atleast_1d(np.asarray(tau, dtype=float)) - self.tau_D
        om = self.modes.omega[:, None]
        flex = om[:, 0] > 0.0
        wt = om * t[None, :]
        cos, sin = np.cos(wt), np.sin(wt)
        om_safe = np.where(flex[:, None], om, 1.0)
        q = self.a[:, None] * cos + np.where(flex[:, None], self.c[:, None] * sin / om_safe,
                                             self.c[:, None] * t[None, :])
        qd = np.where(flex[:, None], -self.a[:, None] * om * sin + self.c[:, None] * cos,
                      self.c[:, None] * np.ones_like(t)[None, :])
        return q, qd

    def root_moment(self, tau):
        """M_R(tau) = W''(0, tau), the root bending moment over EI/L."""
        q, _ = self.q(tau)
        return self.modes.curvature(0.0)[:, 0] @ q

    def fields(self, s, tau, j=0):
        """j-th s-derivative of W and of W_tau at (s, tau): arrays (len(tau), len(s))."""
        q, qd = self.q(tau)
        d = self.modes.derivative(s, j)
        return q.T @ d, qd.T @ d


def response(case: Case, state: LockState, n_modes: int) -> ModalResponse:
    """Project the lock-up fields on the modes with the mass inner product (accurate quadrature)."""
    if case.fixed_hub and (state.v != 0.0 or state.v_dot != 0.0):
        raise ParameterError("a fixed hub (m_R = inf) needs v = v_dot = 0 at lock-up, "
                             f"got v={state.v}, v_dot={state.v_dot}")
    md = modes(case, n_modes)
    s_q, w_q = quadrature(md.beta[-1])
    phi_q, phi_0, phi_1 = md.shape(s_q), md.shape(0.0)[:, 0], md.shape(1.0)[:, 0]
    W, V = state.displacement, state.velocity
    a = md.inner(phi_q, phi_0, phi_1, W(s_q), W(0.0), W(1.0), w_q)
    c = md.inner(phi_q, phi_0, phi_1, V(s_q), V(0.0), V(1.0), w_q)
    return ModalResponse(md, state.tau_D, a, c)


def _moment_terms(resp: ModalResponse):
    """M_R(tau_D + t) = sum_n g_n cos(omega_n t) + h_n sin(omega_n t) over the flexible modes
    (the rigid translation has no curvature)."""
    md = resp.modes
    f = slice(md.n_rigid, None)
    d2 = md.curvature(0.0)[f, 0]
    om = md.omega[f]
    return d2 * resp.a[f], d2 * resp.c[f] / om, om


def _msum(t, g, h, om):
    """sum_n g_n cos(om_n t) + h_n sin(om_n t), evaluated in chunks to bound memory."""
    t = np.atleast_1d(t)
    out = np.empty(len(t))
    step = max(1, 2_000_000 // max(1, len(om)))
    for i in range(0, len(t), step):
        wt = np.outer(t[i:i + step], om)
        out[i:i + step] = np.cos(wt) @ g + np.sin(wt) @ h
    return out


def _peak(g, h, om, window: float, n_low: int = _PEAK_LOW):
    """max |M_R(t)| for t in [0, window] and where, for M_R = sum of the given sinusoids.

    The high modes have small amplitudes but short periods; resolving them everywhere costs
    ~N^3.  So: split M = L + T, L the n_low lowest modes, |T| <= A = sum of the tail amplitudes.
    On a grid resolving L (_PEAK_PPP points per period of its highest mode) |L| exceeds its node
    values inside a cell by at most K h^2 / 8, K = sum amp omega^2.  The argmax t* of |M| has
    |L(t*)| >= max|M| - A >= max_nodes|L| - 2A, so only cells whose node values plus K h^2/8 reach
    that threshold can hold t*; those are searched with the full sum on a grid resolving every
    mode, and the best point is polished by a bounded Brent search (a grid alone locates the
    maximum of the sinusoid sum only to O(h^2)).  Returns (peak, t_peak, points evaluated).
    """
    amp = np.hypot(g, h)
    n_low = min(n_low, len(om))
    gl, hl, ol = g[:n_low], h[:n_low], om[:n_low]
    A = float(amp[n_low:].sum())
    nc = int(math.ceil(window * _PEAK_PPP * ol[-1] / (2.0 * math.pi))) + 1
    tc = np.linspace(0.0, window, nc)
    Lc = np.abs(_msum(tc, gl, hl, ol))
    hc = window / (nc - 1)
    slack = hc * hc / 8.0 * float(np.sum(amp[:n_low] * ol * ol))
    cell_max = np.maximum(Lc[:-1], Lc[1:]) + slack
    cand = np.nonzero(cell_max >= Lc.max() - 2.0 * A)[0]
    # merge contiguous candidate cells into intervals [tc[i0], tc[i1 + 1]]
    breaks = np.nonzero(np.diff(cand) > 1)[0]
    starts = np.concatenate([[cand[0]], cand[breaks + 1]])
    stops = np.concatenate([cand[breaks], [cand[-1]]])
    hf_target = 2.0 * math.pi / (_PEAK_PPP * float(om[-1]))
    best, t_best, n_eval, h_best = -1.0, 0.0, nc, hc
    for i0, i1 in zip(starts, stops):
        a, b = tc[i0], tc[i1 + 1]
        n = max(2, int(math.ceil((b - a) / hf_target)) + 1)
        tf = np.linspace(a, b, n)
        m = np.abs(_msum(tf, g, h, om))
        n_eval += n
        j = int(np.argmax(m))
        if m[j] > best:
            best, t_best, h_best = float(m[j]), float(tf[j]), (b - a) / (n - 1)
    lo, hi = max(0.0, t_best - h_best), min(window, t_best + h_best)
    if hi > lo:
        r = minimize_scalar(lambda x: -abs(float(_msum(x, g, h, om)[0])), bounds=(lo, hi),
                            method="bounded", options={"xatol": 1e-13 * max(1.0, window)})
        if -r.fun > best:
            best, t_best = float(-r.fun), float(r.x)
    return best, t_best, n_eval


@dataclass(frozen=True)
class PeakEstimate:
    value: float          # the estimate of the converged peak
    error: float          # its estimated error
    extrapolated: bool    # Richardson value (else the plain sum)
    plain: float          # the plain peak of the n-mode sum
    t: float              # where the plain sum peaks, after tau_D
    grid_points: int      # of the plain sum's peak search


def _estimate(g, h, om, window: float, n: int) -> PeakEstimate:
    """The peak from the plain sums p of n/8, n/4, n/2 and n modes.

    Where all three successive differences have one sign and halve per doubling (ratios in
    [1.8, 2.2]: the C/N tail established over three doublings; two are not enough, measured:
    m_T = 0.25, m_R = 0.5 halves once near N = 60, then converges faster), the estimate is the
    Richardson value 2 p(n) - p(n/2) and its error the change of that value from n/2 to n
    (conservative: with a C'/N^2 remainder the change is 3x the error).  Otherwise (a free hub's
    modes beat, and the sequence is not monotone) the plain p(n), with the larger of its last two
    changes as its error."""
    p8, p4, p2 = (_peak(g[:m], h[:m], om[:m], window)[0] for m in (max(1, n // 8), max(1, n // 4), max(1, n // 2)))
    p1, t1, grid = _peak(g[:n], h[:n], om[:n], window)
    d = np.diff([p8, p4, p2, p1])
    if d[0] * d[1] > 0 and d[1] * d[2] > 0 and all(1.8 <= d[i] / d[i + 1] <= 2.2 for i in (0, 1)):
        est = 2.0 * p1 - p2
        return PeakEstimate(est, abs(est - (2.0 * p2 - p4)), True, p1, t1, grid)
    return PeakEstimate(p1, float(max(abs(d[1]), abs(d[2]))), False, p1, t1, grid)


MAX_PEAK_SAMPLES = 10_000_000
"""The most times the peak search may sum the modes at (a float each per mode: ~1 GB of work at 12
modes): beyond, the modes span too many periods of the highest within the window (a tip mass
1e30 times the boom's asked 3e15 samples, 22 PiB)."""


def check_window(case: Case, periods: float) -> None:
    """Refuse a post-lock window the peak search cannot sample within MAX_PEAK_SAMPLES: it resolves
    the _PEAK_LOW lowest modes over the whole window (periods of omega_1, _PEAK_PPP points a period
    of the highest of them; the rest only where the peak can be).  The ratio of their frequencies
    depends on m_T and m_R alone (omega = beta^2 sqrt(H1/k)); it grows as sqrt(m_T) with a heavy tip."""
    md = modes(case, _PEAK_LOW)
    ratio = float(md.omega[-1]) / md.omega_1
    needed = periods * _PEAK_PPP * ratio
    if needed > MAX_PEAK_SAMPLES:
        raise ParameterError(f"m_T = {case.m_T:g} (with m_R = {case.m_R:g}) spreads the locked boom's {md.n_flexible} "
                             f"modes over omega_N / omega_1 = {ratio:.3g}: resolving the peak root moment over "
                             f"{periods:g} periods takes ~{needed:.3g} samples, more than {MAX_PEAK_SAMPLES:.0e}")


def post_lock(case: Case, state: LockState, *, n_modes: int | None = DEFAULT_N_MODES,
              periods: float = 2.0, n_points: int = 2001, tol: float = MODAL_TOL) -> PostLock:
    """Root bending moment after lock-up by modal superposition (memo eq 14, fig 9).

    n_modes flexible modes (plus the rigid translation for a free hub); None: N = 60, 120, 240
    until the peak's estimated error is within ``tol`` of it (relative).  The window is
    periods * 2 pi / omega_1 after tau_D, omega_1 the first flexible frequency; M_R is returned on
    n_points uniform tau values with the N modes (for plotting: the high modes are not resolved
    there), while the peak is searched with every mode kept resolved (see _peak), then refined.

    M_R_peak is ``_estimate``'s value: the Richardson value where the sums of N/4, N/2, N modes
    converge like 1/N, else the plain sum.  info: n_modes, omega_1, periods, M_R_peak_error (the
    estimate's error), extrapolated, M_R_peak_sum (the plain N-mode peak), tau_peak (where the
    plain sum peaks), peak_grid_points.
    The peak depends on the window.  Rigid-deploy state, m_T = 1, k = 0.1: with a fixed hub the
    largest |M_R| comes after about 1.26 periods of omega_1 (the first-quarter-period maximum is
    5 % lower) and nothing larger follows; with a free hub (m_R = 1) the beating of the modes keeps
    raising it slowly (1.026 at 2 periods, 1.036 at 10).  The memo does not state its window.
    """
    periods = check_periods("periods", periods)
    n_points = int(n_points)
    if n_points < 2:
        raise ParameterError(f"n_points must be >= 2, got {n_points}")
    if n_modes is not None and (isinstance(n_modes, bool) or int(n_modes) != n_modes or n_modes < 1):
        raise ParameterError(f"n_modes must be a whole number >= 1 or None, got {n_modes!r}")
    tol = real("tol", tol)
    if not tol > 0:
        raise ParameterError(f"tol must be > 0, got {tol}")
    check_window(case, periods)
    n = N_MODES_START if n_modes is None else int(n_modes)
    while True:
        resp = response(case, state, n)
        window = periods * 2.0 * math.pi / resp.modes.omega_1
        g, h, om = _moment_terms(resp)
        e = _estimate(g, h, om, window, n)
        if n_modes is not None or e.error <= tol * abs(e.value) or 2 * n > N_MODES_MAX:
            break
        n *= 2
    # the plain sum's peak instant among the samples: the grid alone misses a peak carried by modes
    # it does not resolve (m_R -> 0, k past the threshold), and the samples would then understate it
    tau = state.tau_D + np.union1d(np.linspace(0.0, window, n_points), [e.t])
    info = {"n_modes": n, "omega_1": resp.modes.omega_1, "periods": periods, "M_R_peak_error": e.error,
            "extrapolated": e.extrapolated, "M_R_peak_sum": e.plain, "tau_peak": state.tau_D + e.t,
            "peak_grid_points": e.grid_points}
    return PostLock(tau=tau, M_R=resp.root_moment(tau), M_R_peak=e.value, window=window, info=info)
