"""The ``ritz`` level's equations: the inextensible boom's angle field in N assumed modes.

Why this formulation.  The memo's lesson is that a reduced model must keep a *consistent* set of
nonlinear terms; its f4 gets there by expanding kinematics and the inextensibility constraint
(eq 2, u = -(3/5) w^2) to first nonlinear order, for one cubic shape.  Expanding further in w
and in more modes multiplies the terms.  Taking the boom's tangent angle as the unknown makes the
boom inextensible by construction (no constraint, no axial load P, eq A6) and leaves no
nonlinear term to choose: the kinematics are exact, positions are integrals of the tangent, and
Lagrange's equations of the resulting kinetic and potential energies are consistent for any N.
Energy (no damper) and y-momentum (free hub) are then conserved exactly by the equations; the
quadrature below keeps that exact (see ``assemble``), so only the integrator's error remains.

Model (memo's nondimensional units: lengths over L, tau = omega_p t, energies over kbar).
Root angle theta from +y towards +x (memo fig 2); hub displacement v along y (free hub: half hub
mass m_R; fixed hub: v = 0).  Angle field and positions, s in [0, 1]:

    phi(s, tau) = theta + sum_i q_i psi_i(s),     psi_i(0) = 0  (the root tangent is theta)
    r(s) = (0, v) + int_0^s (sin phi, cos phi) ds'

    T = 1/(2 H1) [ int_0^1 |r_tau|^2 ds + m_T |r_tau(1)|^2 + m_R v_tau^2 ]       (boom, tip, hub)
    V = (pi/2 - theta)^2 / 2  +  (1 / 2k) int_0^1 phi_s^2 ds                     (spring, bending)
    Q_theta = -2 zeta theta_tau                                                   (root damper)

H1 = 1/3 + m_T; (EI/L)/kbar = 1/k gives the bending weight; the spring is preloaded by pi/2 at
tau = 0 and neutral at lock-up, as the memo's T = kbar (pi/2 - theta) - c theta_dot.  Outputs:
w = (r(1) - r(0)) . e2, e2 = (-cos theta, sin theta) (the tip deflection in the root-tangent
frame, as models/build.py kinematics()), and the root bending moment over EI/L,
M_R = -phi_s(0) (sign: the y-curvature W''(0) of the locked boom along +x, as reduced/postlock.py
and the Exudyn sensor).

Modes.  psi_i = -W_i' with W_i the clamped-free modes of the locked boom with its tip mass
(memo eq 14 with m_R = inf, from reduced/postlock.py), mass-normalised.  Why: they satisfy the
essential condition psi(0) = 0 and the natural one psi'(1) = 0 (no tip moment), their bending
stiffness int psi_i' psi_j' ds = beta_i^4 delta_ij is diagonal and, linearised at rest, their
mass matrix is the identity, so the basis is well conditioned for any N; and after lock-up with a
fixed hub they *are* the eigenmodes of the locked boom, so the post-lock-up phase (the same model
with theta held) is eq 14's modal solution with N modes plus the nonlinear terms.  Polynomials
s^i would need orthogonalising and lose conditioning past N ~ 10.

Quadrature.  Gauss-Legendre nodes s_j on [0, 1] with the spectral integration matrix C
((C f)_j = int_0^{s_j} f, exact for polynomials of degree < n_g): discrete positions
r_j = (0, v) + sum_l C_jl (sin phi_l, cos phi_l), tip r(1) = r_root + sum_l w_l (sin, cos).  The
discrete kinetic energy is that of point masses w_j at r_j plus m_T at r(1) and m_R at the hub,
all *holonomic* functions of (theta, v, q); ``assemble`` computes its Lagrange equations exactly
(M(x) x'' + c(x, x') = forces, with the exact Coriolis and centripetal terms of that M), so the
discrete model conserves energy and momentum exactly for any n_g; n_g only sets how well it
approximates the continuous boom (``N_QUAD``, measured in tests/test_ritz.py).

State layout, as the generated levels: y = (theta, v, q_1..q_N, theta', v', q_1'..q_N').
Everything numerical is packed into one float array ``p`` (``pack``), so the one integrator of
reduced/integrate.py runs it beside the generated levels.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numba import njit

from ..case import Case, ParameterError

RITZ = -1          # system id of this level in reduced/integrate.py (the generated ones are >= 0)
_HEAD = 9          # p[0:9] = k, zeta, m_T, m_R, N, n_g, fixed hub, theta locked, sum of the masses mu


def n_quad(n_modes: int) -> int:
    """Gauss points along the boom for N modes: the N-th mode has ~N - 1/2 half-waves, and the
    Legendre interpolant of cos(beta s) on [0, 1] converges once n_g exceeds ~beta/2 + a margin.
    2N + 8, measured at k = 1, m_T = 1 against 2N + 16: tau_D moves by 3e-12 (N = 4, zeta = 0.02)
    and 7e-9 (zeta = 0, every mode excited); tests/test_ritz.py pins it."""
    return 2 * int(n_modes) + 8


@lru_cache(maxsize=None)
def _gauss(n_g: int):
    """Gauss-Legendre nodes and weights on [0, 1] and the spectral integration matrix C."""
    x, w = np.polynomial.legendre.leggauss(n_g)
    V = np.polynomial.legendre.legvander(x, n_g - 1)
    Vint = np.empty_like(V)
    for j in range(n_g):
        c = np.zeros(n_g)
        c[j] = 1.0
        Vint[:, j] = np.polynomial.legendre.legval(x, np.polynomial.legendre.legint(c, lbnd=-1.0))
    C = 0.5 * np.linalg.solve(V.T, Vint.T).T          # C = Vint V^-1, ds = dx / 2
    return 0.5 * (x + 1.0), 0.5 * w, C


@dataclass(frozen=True, eq=False)
class Basis:
    """Tables of N modes on the n_g Gauss nodes: psi (n_g, N), stiffness K = int psi' psi' (N, N),
    psi'(0) (N,) for the root moment, and the quadrature s, weights, C."""

    n_modes: int
    s: np.ndarray
    weights: np.ndarray
    C: np.ndarray
    psi: np.ndarray
    K: np.ndarray
    dpsi0: np.ndarray


@lru_cache(maxsize=64)
def basis(m_T: float, n_modes: int, n_g: int | None = None) -> Basis:
    """psi_i = -W_i' of the first N clamped-free modes with tip mass m_T (reduced/postlock.py)."""
    from .postlock import quadrature, modes

    n_modes = int(n_modes)
    if n_modes < 1:
        raise ParameterError(f"modes must be an integer >= 1, got {n_modes}")
    n_g = n_quad(n_modes) if n_g is None else int(n_g)
    md = modes(Case(1.0, m_T=m_T), n_modes)        # k only scales the frequencies
    s, w, C = _gauss(n_g)
    psi = -md.derivative(s, 1).T
    sq, wq = quadrature(md.beta[-1])               # fine composite rule for the exact stiffness
    d2 = md.derivative(sq, 2)
    K = (d2 * wq) @ d2.T
    return Basis(n_modes, s, w, C, psi, K, -md.derivative(0.0, 2)[:, 0])


def one_mode_basis(psi, dpsi, n_g: int) -> Basis:
    """A one-mode basis from a slope function psi(s) and its derivative (tests: the memo's cubic,
    eq 1, psi = -W')."""
    s, w, C = _gauss(n_g)
    sq, wq = _gauss(64)[:2]
    K = np.array([[np.sum(wq * dpsi(sq) ** 2)]])
    return Basis(1, s, w, C, np.asarray(psi(s), dtype=float)[:, None], K, np.array([float(dpsi(0.0))]))


def pack(case: Case, b: Basis, locked: bool = False) -> np.ndarray:
    """The float array p the compiled right-hand side reads (layout: ``_unpack``), with the
    constant mass kernel of the nodes and the tip (``assemble``): T = B^T diag(mu) B and
    tau = B^T mu, B = (C; w) the nodes' and the tip's integration rows, mu = (w, m_T) / H1."""
    H1 = 1.0 / 3.0 + case.m_T
    B = np.vstack([b.C, b.weights])
    mu = np.append(b.weights, case.m_T) / H1
    T = (B.T * mu) @ B
    head = [case.k, case.zeta, case.m_T, 0.0 if case.fixed_hub else case.m_R, b.n_modes, len(b.s),
            1.0 if case.fixed_hub else 0.0, 1.0 if locked else 0.0, mu.sum()]
    return np.concatenate([head, b.psi.ravel(), b.psi.T.ravel(), 0.5 * (T + T.T).ravel(), mu @ B,
                           b.K.ravel()])


@njit(cache=True)
def _unpack(p):
    N, n_g = int(p[4]), int(p[5])
    o = _HEAD
    psi = p[o:o + n_g * N].reshape((n_g, N))
    o += n_g * N
    psiT = p[o:o + n_g * N].reshape((N, n_g))
    o += n_g * N
    T = p[o:o + n_g * n_g].reshape((n_g, n_g))
    o += n_g * n_g
    tau = p[o:o + n_g]
    o += n_g
    K = p[o:o + N * N].reshape((N, N))
    return N, n_g, psi, psiT, T, tau, K


@njit(cache=True, fastmath={"reassoc", "contract"})    # sums may be reordered (vectorised)
def assemble(y, p, M, b):
    """Mass matrix M (nd x nd) and right-hand side b of M x'' = b, nd = N + 2, unconstrained.

    The point masses mu_j (nodes, then the tip) move with r_j' = (0, v') + sum_l B_jl n_l phi_l',
    n = (cos phi, -sin phi), phi_l' = sum_c Psi_lc x_c' (c: theta, the modes; Psi = (1, psi)).
    Their kinetic energy 2 T = sum_j mu_j |r_j'|^2 + m_R v'^2 / H1 is therefore, with the constant
    kernel T_lm = sum_j mu_j B_jl B_jm and tau_l = sum_j mu_j B_jl (``pack``),

        M_ab = sum_lm Psi_la Psi_mb T_lm cos(phi_l - phi_m),   M_va = -sum_l tau_l sin(phi_l) Psi_la,
        M_vv = (sum mu + m_R / H1),

    and the velocity-product terms of its Lagrange equations (minus J^T mu a at x'' = 0, a_j =
    sum_l B_jl (-sin phi_l, -cos phi_l) phi_l'^2) are

        b_a = -sum_lm Psi_la T_lm phi_m'^2 sin(phi_l - phi_m),   b_v = sum_m tau_m cos(phi_m) phi_m'^2,

    the same equations as summing the point masses' Jacobians J_j^T mu_j J_j one by one, at half
    the work (one n_g x n_g product with Psi instead of two for the Jacobians).  Then b gets
    -dV/dx + Q.
    """
    k, zeta, m_R = p[0], p[1], p[3]
    N, n_g, psi, psiT, T, tau, K = _unpack(p)
    nd = N + 2
    H1 = 1.0 / 3.0 + p[2]
    th, dth = y[0], y[nd]
    work = np.empty(4 * n_g + N + 1)   # one allocation: cos, sin, phi'^2 at the nodes; rows of P, Q
    cs, sn, e, P = work[:n_g], work[n_g:2 * n_g], work[2 * n_g:3 * n_g], work[3 * n_g:4 * n_g]
    Q = work[4 * n_g:]
    for l in range(n_g):
        ph, dph = th, dth
        for i in range(N):
            ph += psi[l, i] * y[2 + i]
            dph += psi[l, i] * y[nd + 2 + i]
        cs[l], sn[l] = math.cos(ph), math.sin(ph)
        e[l] = dph * dph
    for r in range(nd):
        b[r] = 0.0
        for c2 in range(nd):
            M[r, c2] = 0.0
    for l in range(n_g):
        cl, sl = cs[l], sn[l]
        q0 = 0.0
        r = 0.0
        for m in range(n_g):
            t = T[l, m]
            pm = t * (cl * cs[m] + sl * sn[m])
            P[m] = pm
            q0 += pm
            r += t * e[m] * (sl * cs[m] - cl * sn[m])
        Q[0] = q0
        for i in range(N):
            acc = 0.0
            row = psiT[i]
            for m in range(n_g):
                acc += P[m] * row[m]
            Q[i + 1] = acc
        # M_ab += Psi_la Q_b (a <= b), b_a -= Psi_la r; coordinates: column 0 theta, i + 1 -> 2 + i
        for c2 in range(N + 1):
            M[0, 0 if c2 == 0 else c2 + 1] += Q[c2]
        b[0] -= r
        ts = tau[l] * sl
        M[0, 1] -= ts
        b[1] += tau[l] * cl * e[l]
        for i in range(N):
            g = psi[l, i]
            for c2 in range(i + 1, N + 1):
                M[2 + i, c2 + 1] += g * Q[c2]
            M[1, 2 + i] -= ts * g
            b[2 + i] -= g * r
    M[1, 1] = p[8] + m_R / H1
    for r2 in range(nd):               # symmetric fill
        for c2 in range(r2):
            M[r2, c2] = M[c2, r2]
    b[0] += (math.pi / 2 - th) - 2.0 * zeta * dth                   # spring, damper
    for i in range(N):
        acc = 0.0
        for jj in range(N):
            acc += K[i, jj] * y[2 + jj]
        b[2 + i] -= acc / k                                          # bending
    return M, b


@njit(cache=True)
def accel(y, p, out):
    """y' = f(y): velocities, then M x'' = b with the fixed-hub (v'' = 0) and locked-root
    (theta'' = 0) rows imposed, solved by Cholesky (M is symmetric positive definite)."""
    N = int(p[4])
    nd = N + 2
    work = np.empty(nd * (nd + 1))
    M = work[:nd * nd].reshape((nd, nd))
    b = work[nd * nd:]
    assemble(y, p, M, b)
    for r in range(2):                       # r = 0: theta locked (p[7]); r = 1: hub fixed (p[6])
        if p[7 - r] != 0.0:
            for c in range(nd):
                M[r, c] = 0.0
                M[c, r] = 0.0
            M[r, r] = 1.0
            b[r] = 0.0
    for i in range(nd):                      # Cholesky M = L L^T in place (lower triangle)
        for j in range(i + 1):
            s = M[i, j]
            for m in range(j):
                s -= M[i, m] * M[j, m]
            if i == j:
                if s <= 0.0:
                    raise ZeroDivisionError("mass matrix not positive definite")
                M[i, i] = math.sqrt(s)
            else:
                M[i, j] = s / M[j, j]
    for i in range(nd):                      # L z = b, L^T x = z
        s = b[i]
        for m in range(i):
            s -= M[i, m] * b[m]
        b[i] = s / M[i, i]
    for i in range(nd - 1, -1, -1):
        s = b[i]
        for m in range(i + 1, nd):
            s -= M[m, i] * b[m]
        b[i] = s / M[i, i]
    for i in range(nd):
        out[i] = y[nd + i]
        out[nd + i] = b[i]


def mass_matrix(y, p) -> np.ndarray:
    """The unconstrained mass matrix at state y (Python side: energy, momentum, latch)."""
    nd = int(p[4]) + 2
    M, _ = assemble(np.asarray(y, dtype=float), p, np.empty((nd, nd)), np.empty(nd))
    return M


def energy(y, p) -> float:
    """T + V over kbar (conserved without the damper)."""
    nd = int(p[4]) + 2
    K = _unpack(p)[-1]
    y = np.asarray(y, dtype=float)
    xd, q = y[nd:], y[2:nd]
    return float(0.5 * xd @ mass_matrix(y, p) @ xd + 0.5 * (math.pi / 2 - y[0]) ** 2
                 + 0.5 * q @ K @ q / p[0])


def y_momentum(y, p) -> float:
    """dT/dv' = total y-momentum of hub, boom and tip over (mbar_B L omega_p H1) (free hub)."""
    nd = int(p[4]) + 2
    y = np.asarray(y, dtype=float)
    return float(mass_matrix(y, p)[1] @ y[nd:])


def outputs(y, b: Basis):
    """(theta, v, w) of states y, shape (n,) or (n, m): w = (r(1) - r(0)) . e2 = sum_l w_l sin(theta - phi_l)."""
    nd = b.n_modes + 2
    th = y[0]
    phi = th + b.psi @ y[2:nd]
    return th, y[1], b.weights @ np.sin(th - phi)


def root_moment(q, b: Basis):
    """M_R = -phi_s(0) = -sum_i q_i psi_i'(0), over EI/L (q: (N,) or (N, n))."""
    return -(b.dpsi0 @ q)
