"""The derivation: the memo's route equals ours, the g vectors are the memo's, the code is the algebra."""
import random

import numpy as np
import pytest
import sympy as sp

from boomdeploy.reduced import derivation as D
from boomdeploy.reduced._generated import SYSTEMS

th, V, q = D.DOF
d1, d2 = (lambda f: sp.diff(f, D.tau)), (lambda f: sp.diff(f, D.tau, 2))
It = {"I_ww": D.I_ww, "I_vv": D.I_vv, "I_vw": D.I_vw, "I_tw": D.I_tw, "I_tv": D.I_tv}


def zero(expr):
    return sp.simplify(sp.expand(expr)) == 0


@pytest.mark.slow
def test_generated_module_is_what_the_derivation_writes():
    assert D.GENERATED.read_text() == D.generate_source()


def test_h_integrals_are_the_appendix_values():
    m = D.m_T
    assert [sp.simplify(H - m) for H in (D.H1, D.H2, D.H3, D.H4, D.H5)] == [
        sp.Rational(1, 3), sp.Rational(33, 140), sp.Rational(11, 40), sp.Rational(1, 2), sp.Rational(3, 8)]


def test_inextensibility_is_zero_mean_axial_strain():
    """Eq (2): int_0^1 (U' + W'^2 / 2) ds = 0 with the shapes of eq (1)."""
    s, w = D.s, sp.Symbol("w")
    u = sp.Symbol("u")
    strain = sp.integrate(u + sp.diff(w * D.phi, s) ** 2 / 2, (s, 0, 1))
    assert sp.solve(strain, u) == [-sp.Rational(3, 5) * w**2]


def test_axial_load_route_of_the_memo_gives_the_same_equations():
    """(A6) then eq (2), the memo's route, equals the constrained Lagrangian; P leads with theta'^2."""
    rows, P = D.rows_via_axial_load()
    assert all(zero(r) for r in rows - D.exact_rows(True))
    assert zero(P.subs({q: 0, d1(q): 0, d2(q): 0, d2(V): 0}) - d1(th) ** 2)


def test_linear_part_is_the_memo_mass_matrix():
    E = D.linear_rows()
    acc = [d2(x) for x in D.DOF]
    M = E.jacobian(sp.Matrix(acc))
    st = sp.sin(th)
    memo = sp.Matrix([[1, -D.I_tv * st, -D.I_tw], [-D.I_tv * st, D.I_vv, D.I_vw * st],
                      [-D.I_tw, D.I_vw * st, D.I_ww]])
    assert all(zero(e) for e in M - memo)
    # and the exact equations reduce to it at zero deflection and rest
    exact = D.exact_rows(True).jacobian(sp.Matrix(acc)).subs(q, 0)
    assert all(zero(e) for e in exact - memo)


def test_g1_g2_g3_are_eqs_4b_4c_4d():
    g1, g2, g3, _ = D.g_vectors()
    st, ct = sp.sin(th), sp.cos(th)
    memo_g1 = sp.Matrix([
        D.I_vw * q * d2(V) * ct,
        D.I_vw * (d2(th) * q * ct - d1(th) ** 2 * q * st + 2 * d1(th) * d1(q) * ct) - D.I_tv * d1(th) ** 2 * ct,
        -D.I_ww * q * d1(th) ** 2])
    memo_g2 = sp.Matrix([D.I_ww * (q**2 * d2(th) + 2 * q * d1(q) * d1(th)), 0, 0])
    memo_g3 = sp.Matrix([0, 0, sp.Rational(6, 5) * q * d1(th) ** 2])
    for mine, memo in ((g1, memo_g1), (g2, memo_g2), (g3, memo_g3)):
        assert all(zero(e) for e in mine - memo)


def test_g4_differs_from_printed_A10_in_one_bracket_only():
    """Errata E3: g4^(theta) has [1 - (3/10)(w/L)^2] where the memo prints [1 - (6/5)(w/L)^2]."""
    g4 = D.g_vectors()[3]
    diff = sp.expand(g4 - D.printed_g4())
    assert zero(diff[1]) and zero(diff[2])
    assert zero(diff[0] + sp.Rational(27, 25) * q**4 * d2(th))


def _state_subs(y, acc):
    rep = {}
    for x, x0, x1, x2 in zip(D.DOF, y[:3], y[3:], acc):
        rep[d2(x)] = x2
        rep[d1(x)] = x1
    return rep, dict(zip(D.DOF, y[:3]))


@pytest.mark.parametrize("level", D.LEVELS + D.PRINTED)
@pytest.mark.parametrize("fixed", [False, True])
def test_generated_code_evaluates_to_the_symbolic_residual(level, fixed):
    """At random states, A d'' - b from the generated code equals the sympy residual E."""
    rng = random.Random(hash((level, fixed)) % 1000)
    rows = D.residual(level)
    if fixed:
        rows = D.fix_hub(rows)
    params = {D.k: 0.7, D.zeta: 0.03, D.m_T: 0.8, D.m_R: 2.5}
    for _ in range(3):
        y = [rng.uniform(-1.5, 1.5) for _ in range(6)]
        if fixed:
            y[1] = y[4] = 0.0
        if level.startswith("rigid"):
            y[2] = y[5] = 0.0
        acc = [rng.uniform(-2, 2) for _ in range(3)]
        e = SYSTEMS[(level, fixed)](np.array(y), 0.7, 0.03, 0.8, 0.0 if fixed else 2.5)
        A = sp.Matrix(3, 3, e[:9])
        b = sp.Matrix(e[9:])
        numeric = A * sp.Matrix(acc) - b
        r1, r0 = _state_subs(y, acc)
        symbolic = rows.subs(params).subs(r1).subs(r0).evalf()
        assert max(abs(float(a - b)) for a, b in zip(numeric, symbolic)) < 1e-12
