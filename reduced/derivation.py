"""The memo's deployment equations, derived with sympy from its own assumptions.

Assumptions (NASA TM-87617): kinematics (A4)-(A5), xi = (sL+U) sin(theta) - W cos(theta),
eta = v + (sL+U) cos(theta) + W sin(theta); shapes eq (1), W = w s^2 (3-s)/2, U = u s;
bending energy from (A2); inextensibility eq (2), u/L = -(3/5)(w/L)^2, which is what eliminating
the axial load P with (A6) amounts to (P is the multiplier of that constraint: P du + (6P/5L) w dw
= P d(u + 3w^2/5L)).  Everything is made nondimensional as in the memo: lengths over L, time
tau = omega_p t, equations divided by mbar_B L^2 omega_p^2 H_1 = kbar.

Symbols: ``theta`` root rotation, ``V`` = v/L hub displacement, ``q`` = w/L tip deflection,
``d = (theta, V, q)``; ``m_T``, ``m_R`` mass ratios; ``k`` stiffness; ``zeta`` damping ratio.

Each level is a residual ``E(d, d', d'') = M d'' + D d' + K d + f_j - F`` (eq 3, 4a) with
    linear  f = 0, M = M(theta) with its sin(theta) terms (the memo's "linear" equations),
    f1..f4  f_j = g_1 + ... + g_j (eqs 4b-4d, A7-A10),
    rigid   w = 0, w row struck: eq (7) (see errata E4: the printed eq 7 lacks a term),
and two variants for the errata: ``f4-printed`` (A10 as printed) and ``rigid-printed`` (eq 7 as
printed).  ``python -m boomdeploy.reduced.derivation`` writes the numeric module ``_generated.py``;
tests/test_derivation.py proves that file equals what this module derives.
"""
from __future__ import annotations

import sys
from functools import lru_cache
from pathlib import Path

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from .levels import DERIVED as LEVELS      # the levels whose equations this module derives
from .levels import PRINTED

tau = sp.Symbol("tau")
k, zeta, m_T, m_R = sp.symbols("k zeta m_T m_R", positive=True)
s = sp.Symbol("s")
theta, V, q = (sp.Function(n)(tau) for n in ("theta", "V", "q"))
DOF = (theta, V, q)


# Shape functions, eq (1), and the inertia integrals H_1..H_6 of the Appendix.
phi = s**2 * (3 - s) / 2
H1 = sp.integrate(s**2, (s, 0, 1)) + m_T
H2 = sp.integrate(phi**2, (s, 0, 1)) + m_T
H3 = sp.integrate(s * phi, (s, 0, 1)) + m_T
H4 = sp.integrate(s, (s, 0, 1)) + m_T
H5 = sp.integrate(phi, (s, 0, 1)) + m_T
H6 = 1 + m_T + m_R
I_ww, I_vv, I_vw, I_tw, I_tv = (H / H1 for H in (H2, H6, H5, H3, H4))


def _d(f, n=1):
    return sp.diff(f, tau, n)


def kinetic_energy(a):
    """T / (mbar_B L^2 omega_p^2 H_1) for axial tip displacement a = u/L (exact in the shapes).

    Velocity of point s: v' e_y + (U' + W theta') e1 + (W' - (s + U) theta') e2, with
    e1 = (sin, cos), e2 = (-cos, sin); integrated over the boom plus the tip mass (s = 1) and the
    half hub mass m_R (moves with v only).
    """
    r = sp.Matrix([(s + a * s) * sp.sin(theta) - q * phi * sp.cos(theta),
                   V + (s + a * s) * sp.cos(theta) + q * phi * sp.sin(theta)])
    rdot = _d(r)
    sq = sp.expand(rdot.dot(rdot))
    boom = sp.integrate(sq, (s, 0, 1))
    tip = sq.subs(s, 1)
    return (boom + m_T * tip + m_R * _d(V) ** 2) / (2 * H1)


def potential_energy():
    """Spring (preloaded, neutral at pi/2) plus bending, over kbar: (A2) with eq (1) gives 3EI w^2/2L^3."""
    return (sp.pi / 2 - theta) ** 2 / 2 + sp.Rational(3, 2) / k * q**2


def _lagrange_rows(T, Vpot):
    rows = []
    for x in DOF:
        rows.append(_d(sp.diff(T, _d(x))) - sp.diff(T, x) + sp.diff(Vpot, x))
    rows[0] += 2 * zeta * _d(theta)   # damper, delta Gamma_D, over kbar
    return sp.Matrix(rows)


INEXTENSIBLE = -sp.Rational(3, 5) * q**2     # eq (2)


@lru_cache(maxsize=None)
def exact_rows(inextensible: bool):
    """Lagrange's equations with u = -(3/5) w^2 (the full nonlinear set) or with u = 0."""
    a = INEXTENSIBLE if inextensible else sp.Integer(0)
    return sp.ImmutableMatrix(sp.expand(_lagrange_rows(kinetic_energy(a), potential_energy())))


def linear_rows():
    """M(theta) d'' + D d' + K d - F, the memo's matrices of eq (3)."""
    st = sp.sin(theta)
    M = sp.Matrix([[1, -I_tv * st, -I_tw], [-I_tv * st, I_vv, I_vw * st], [-I_tw, I_vw * st, I_ww]])
    D = sp.diag(2 * zeta, 0, 0)
    K = sp.diag(1, 0, 3 / k)
    F = sp.Matrix([sp.pi / 2, 0, 0])
    d = sp.Matrix(DOF)
    return sp.expand(M * _d(d, 2) + D * _d(d) + K * d - F)


def rows_via_axial_load():
    """The memo's own route to eq (3): u kept free, the axial load P from the u equation (A6),
    (6P/5) w added to the w equation (A2 with eq 1), then u = -(3/5) w^2 (eq 2) substituted.
    Returns (rows, P); tests show the rows equal ``exact_rows(True)``."""
    a = sp.Function("a")(tau)
    T = kinetic_energy(a)
    rows = _lagrange_rows(T, potential_energy())
    u_row = _d(sp.diff(T, _d(a))) - sp.diff(T, a)
    P = -u_row                        # (A6): the u equation is u_row + P = 0
    rows[2] += sp.Rational(6, 5) * q * P
    con = {_d(a, 2): _d(INEXTENSIBLE, 2), _d(a): _d(INEXTENSIBLE)}
    sub = lambda e: sp.expand(e.subs(con).subs(a, INEXTENSIBLE).doit())
    return sp.Matrix([sub(r) for r in rows]), sub(P)


def _deflection_degree(term):
    """Total degree of a term in q, q', q''."""
    pows = term.as_powers_dict()
    return sum(int(e) for b, e in pows.items() if b in (q, _d(q), _d(q, 2)))


@lru_cache(maxsize=None)
def g_vectors():
    """g_1..g_4 grouped as the memo groups them (eqs 4b-4d, A7-A10).

    g_1 + g_2: what Lagrange's equations with u = 0 add to the linear set; g_1 keeps the terms of
    degree <= 1 in the deflection (eq 4b), g_2 the rest (eq 4c).  g_3: differential stiffness,
    (6/5) q theta'^2 in the w row (eq 4d), the rigid-rotation part of P.  g_4: everything the
    inextensibility constraint adds beyond g_3 (A10).
    """
    lin = linear_rows()
    kin = exact_rows(False) - lin
    g1 = sp.zeros(3, 1)
    g2 = sp.zeros(3, 1)
    for i in range(3):
        for term in sp.Add.make_args(sp.expand(kin[i])):
            if _deflection_degree(term) <= 1:
                g1[i] += term
            else:
                g2[i] += term
    g3 = sp.Matrix([0, 0, sp.Rational(6, 5) * q * _d(theta) ** 2])
    g4 = sp.expand(exact_rows(True) - exact_rows(False) - g3)
    return tuple(sp.ImmutableMatrix(g) for g in (g1, g2, g3, g4))


def printed_g4():
    """(A10) as printed, OCR repaired (the OCR shows w'' for w; dots placed where the terms' own
    dimensions put them).  Differs from the derivation in g_4^(theta)'s first bracket only:
    printed [1 - (6/5)(w/L)^2], derived [1 - (3/10)(w/L)^2] (errata E3)."""
    th1, th2 = _d(theta), _d(theta, 2)
    q1, q2 = _d(q), _d(q, 2)
    V2 = _d(V, 2)
    r = sp.Rational
    st, ct = sp.sin(theta), sp.cos(theta)
    g_t = (-r(6, 5) * q**2 * th2 * (1 - r(6, 5) * q**2)
           - r(3, 5) * I_tw * q * (q * q2 + 2 * q1**2)
           - r(12, 5) * q1 * q * th1 * (1 - r(3, 5) * q**2)
           + r(3, 5) * I_tv * q**2 * V2 * st)
    g_v = I_tv * (r(3, 5) * q**2 * (th2 * st + th1**2 * ct) + r(12, 5) * th1 * q1 * q * st
                  - r(6, 5) * (q * q2 + q1**2) * ct)
    g_w = (r(18, 25) * q**2 * (2 * q2 - th1**2 * q) + r(36, 25) * q * q1**2
           - r(6, 5) * I_tv * V2 * q * ct - r(3, 5) * I_tw * th2 * q**2)
    return sp.Matrix([g_t, g_v, g_w])


def residual(level: str) -> sp.Matrix:
    """E(d, d', d'') = 0 for a level, hub free (m_R finite)."""
    g = g_vectors()
    lin = linear_rows()
    if level == "linear":
        return lin
    if level in ("f1", "f2", "f3", "f4"):
        j = int(level[1])
        return sp.expand(lin + sum(g[:j], sp.zeros(3, 1)))
    if level == "f4-printed":
        return sp.expand(lin + g[0] + g[1] + g[2] + printed_g4())
    if level == "rigid":
        return _rigid(exact_rows(False))
    if level == "rigid-printed":
        return _rigid(lin)           # eq (7) as printed: the linear set with w struck
    raise ValueError(f"unknown level {level!r}")


def _rigid(rows):
    """Strike the w row and set w = 0 (eq 7)."""
    zero = {_d(q, 2): 0, _d(q): 0}
    out = sp.Matrix(rows.subs(zero).subs(q, 0))
    out[2] = _d(q, 2)           # w stays 0
    return sp.expand(out)


def fix_hub(rows: sp.Matrix) -> sp.Matrix:
    """m_R = inf: strike the v row, v = 0 (eq 9)."""
    out = sp.Matrix(rows.subs({_d(V, 2): 0, _d(V): 0}).subs(V, 0))
    out[1] = _d(V, 2)
    return sp.expand(out)


def energy(level: str, fixed_hub: bool):
    """Conserved energy (T + V, over kbar) of the levels that come from a Lagrangian:
    f2 (u = 0), f4 (u = -3/5 w^2), rigid; and linear with a fixed hub (constant M).
    The others (f1, f3, linear with a free hub) keep terms of one row without their partner in
    another, so no energy is conserved (tests show it drifts)."""
    if level == "f4":
        T = kinetic_energy(INEXTENSIBLE)
    elif level == "f2":
        T = kinetic_energy(sp.Integer(0))
    elif level == "rigid":
        T = kinetic_energy(sp.Integer(0)).subs(_d(q), 0).subs(q, 0)
    elif level == "linear" and fixed_hub:
        T = (_d(theta) ** 2 - 2 * I_tw * _d(theta) * _d(q) + I_ww * _d(q) ** 2) / 2
    else:
        raise ValueError(f"level {level!r} conserves no energy")
    E = T + potential_energy()
    if fixed_hub:
        E = E.subs({_d(V): 0}).subs(V, 0)
    return sp.expand(E)


def y_momentum(level: str):
    """Total y-momentum of hub, boom and tip over (mbar_B L omega_p H_1), free hub: dT/dV'.
    Conserved by f1..f4 (their v rows are exact) and rigid; not by linear or rigid-printed."""
    a = INEXTENSIBLE if level == "f4" else sp.Integer(0)
    T = kinetic_energy(a)
    if level == "rigid":
        T = T.subs(_d(q), 0).subs(q, 0)
    return sp.expand(sp.diff(T, _d(V)))


# ---------------------------------------------------------------- code generation
STATE = sp.symbols("theta V q dtheta dV dq")
_ACC = sp.symbols("ddtheta ddV ddq")


def to_state(expr):
    rep = {}
    for x, x0, x1, x2 in zip(DOF, STATE[:3], STATE[3:], _ACC):
        rep[_d(x, 2)] = x2
        rep[_d(x)] = x1
    expr = expr.subs(rep)
    return expr.subs(dict(zip(DOF, STATE[:3])))


def numeric(expr, params: dict):
    """A numpy function f(theta, V, q, dtheta, dV, dq) of an expression in theta(tau), V(tau), q(tau)
    and their rates (an energy, a momentum), with the parameters substituted."""
    return sp.lambdify(STATE, to_state(expr).subs(params), "numpy")


def linear_system(level: str, fixed_hub: bool):
    """(A, b) with A d'' = b, in the plain symbols theta, V, q, dtheta, dV, dq."""
    rows = residual(level)
    if fixed_hub:
        rows = fix_hub(rows)
    rows = to_state(rows)
    A = rows.jacobian(sp.Matrix(_ACC))
    b = -rows.subs({a: 0 for a in _ACC})
    return A, b


def _function_source(name, exprs, args):
    reps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x"), optimizations="basic")
    printer = PythonCodePrinter({"standard": "python3", "fully_qualified_modules": False})
    lines = ["@njit(cache=True)", f"def {name}({', '.join(args)}):"]
    lines.append("    theta, V, q, dtheta, dV, dq = y[0], y[1], y[2], y[3], y[4], y[5]")
    for sym, e in reps:
        lines.append(f"    {sym} = {printer.doprint(e)}")
    lines.append(f"    return ({', '.join(_float(printer, e) for e in reduced)},)")
    return "\n".join(lines)


def _float(printer, e):
    """Constant entries as float literals: numba then sees a homogeneous float tuple."""
    return repr(float(e)) if e.is_number else printer.doprint(e)


def generate_source() -> str:
    """The text of _generated.py: for each level and hub, the entries of A (row major) and b,
    compiled with numba, and ``accel(sid, ...)`` dispatching on the index of SYSTEMS."""
    out = ['"""Generated by boomdeploy.reduced.derivation: do not edit. Regenerate with',
           '``python -m boomdeploy.reduced.derivation``; tests/test_derivation.py checks it."""',
           "from math import cos, pi, sin", "", "from numba import njit", ""]
    names = []
    for level in LEVELS + PRINTED:
        for fixed in (False, True):
            A, b = linear_system(level, fixed)
            name = f"{level.replace('-', '_')}_{'fixed' if fixed else 'free'}"
            names.append((level, fixed, name))
            exprs = list(A) + list(b)
            out.append("")
            out.append(_function_source(name, exprs, ["y", "k", "zeta", "m_T", "m_R"]))
            out.append("")
    out.append("")
    out.append("SYSTEMS = {")
    for level, fixed, name in names:
        out.append(f"    ({level!r}, {fixed}): {name},")
    out.append("}")
    out.append("SYSTEM_ID = {key: i for i, key in enumerate(SYSTEMS)}")
    out.append(f"LEVELS = {LEVELS!r}")
    out.append(f"PRINTED = {PRINTED!r}")
    out += ["", "", "@njit(cache=True)", "def accel(sid, y, k, zeta, m_T, m_R):"]
    for i, (_, _, name) in enumerate(names):
        out.append(f"    {'if' if i == 0 else 'elif'} sid == {i}:")
        out.append(f"        return {name}(y, k, zeta, m_T, m_R)")
    out.append("    raise ValueError('unknown system id')")
    return "\n".join(out) + "\n"


GENERATED = Path(__file__).with_name("_generated.py")


def main(argv=None) -> int:
    GENERATED.write_text(generate_source())
    print(f"wrote {GENERATED.name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
