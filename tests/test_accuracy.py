"""Trust in the answers: error bars that bound the error, converged defaults held to the reference
table, fragile first passages and broken conservation laws flagged, edges refused."""
import json
import math

import numpy as np
import pytest

from boomdeploy import Case, Concern, ParameterError, Status
from boomdeploy.cli import main
from boomdeploy.compare.reference import CASES, ladder_bar, load, not_converged
from boomdeploy.models import Accuracy, axial_factor_for, deploy
from boomdeploy.reduced import deploy as reduced_deploy
from boomdeploy.reduced import derivation as D
from boomdeploy.reduced.solve import y_momentum

REFERENCE = load()
TARGET = Accuracy()


def test_reference_table_is_the_documented_benchmark_set():
    assert [r.name for r in REFERENCE] == [name for name, _ in CASES]
    assert all(r.case == c for r, (_, c) in zip(REFERENCE, CASES))
    assert 25 <= len(REFERENCE) <= 35
    assert {r.case.zeta for r in REFERENCE} == {0.0, 0.02}
    assert any(r.case.fixed_hub for r in REFERENCE) and any(not r.case.fixed_hub for r in REFERENCE)
    damped = [r for r in REFERENCE if r.case.zeta > 0]
    assert all(r.status is Status.LOCKED for r in REFERENCE)
    # a converged reference: the damped cases' bars are well inside the defaults' target
    assert all(r.errors.tau_D < TARGET.tau_D / 2 and r.errors.w_lock < TARGET.w_lock / 2 for r in damped)
    assert all(len(r.histories.tau) > 100 and r.histories.theta[-1] == pytest.approx(math.pi / 2, abs=1e-3)
               for r in REFERENCE)


@pytest.mark.parametrize("p", [0.6, 1.0, 2.0, 3.0])
@pytest.mark.parametrize("sign", [lambda i: 1, lambda i: -1, lambda i: (-1) ** i], ids=["above", "below", "oscillating"])
def test_ladder_bar_bounds_the_error_of_a_converging_ladder(p, sign):
    """q(h) = q* +- C h^p at h, h/2, h/4: the bar of the finest covers its error at every order the
    rule takes as asymptotic (p >= 1/2), from either side and oscillating about q*."""
    q = [1.0 + sign(i) * 0.3 * (0.1 / 2**i) ** p for i in range(3)]
    assert abs(q[2] - 1.0) <= ladder_bar(*q) <= 3 * abs(q[2] - q[1]) * (1 + 1e-12)


@pytest.mark.parametrize("q", [(1.0, 1.2, 0.9), (1.0, 0.999, 0.99), (1.0, 0.99, 0.98), (2.0, 2.0, 2.1)],
                         ids=["oscillating, growing", "diverging", "order 0", "stalled then moving"])
def test_ladder_bar_takes_the_range_where_the_ladder_is_not_asymptotic(q):
    """Outside the asymptotic range the last difference bounds nothing: 3 x the range of the three."""
    assert ladder_bar(*q) == pytest.approx(3 * (max(q) - min(q)))
    assert ladder_bar(1.0, math.nan, 1.0) != ladder_bar(1.0, math.nan, 1.0)        # nan where one is missing


def test_shipped_bars_are_the_ladder_rules():
    """The table's bars are what ladder_bar gives for its stored ladders (no hand-made bar), and
    without damping the root rate and the post-lock peak are marked not converged."""
    for r in REFERENCE:
        for q in ("tau_D", "w_lock", "theta_dot_lock", "v_lock", "M_R_peak"):
            rungs = [x[q] for x in r.ladder]
            expected = ladder_bar(*(math.nan if x is None else x for x in rungs))
            assert getattr(r.errors, q) == pytest.approx(expected, nan_ok=True, rel=1e-12), (r.name, q)
        assert {n.quantity for n in not_converged(r.case)} == (
            {"theta_dot_lock", "M_R_peak"} if r.case.zeta == 0 else set())


@pytest.mark.parametrize("ref", [r for r in REFERENCE if r.case.zeta > 0], ids=lambda r: r.name)
@pytest.mark.slow
def test_damped_defaults_are_converged_and_their_bars_bound_the_error(ref):
    """Issue 11: with no discretisation given, within 1e-3 in tau_D and 2e-3 in w_lock of the
    converged value (up to the reference's own bar), and the stated bars cover the difference."""
    d = deploy(ref.case)
    assert d.locked and d.errors is not None
    for q, target in (("tau_D", TARGET.tau_D), ("w_lock", TARGET.w_lock)):
        diff = abs(getattr(d, q) - ref.value(q))
        bar_ref = getattr(ref.errors, q)
        assert diff <= target + bar_ref, q
        assert diff <= getattr(d.errors, q) + bar_ref, q
    assert not [w for w in d.warnings if w.kind is Concern.ERROR_BAR]


UNDAMPED = ("fixed-mT1-k0.1-z0", "fixed-mT1-k3-z0", "free-mR1-mT1-k1-z0")   # a cheap sample of them


@pytest.mark.parametrize("ref", [r for r in REFERENCE if r.name in UNDAMPED], ids=lambda r: r.name)
@pytest.mark.slow
def test_undamped_defaults_are_within_target_or_say_so(ref):
    d = deploy(ref.case)
    assert d.locked
    within = all(abs(getattr(d, q) - ref.value(q)) <= t + getattr(ref.errors, q)
                 for q, t in (("tau_D", TARGET.tau_D), ("w_lock", TARGET.w_lock)))
    flagged = any(w.kind in (Concern.ERROR_BAR, Concern.FRAGILE_PASSAGE) for w in d.warnings)
    assert within or flagged
    # the bars cover the difference, or the passage is flagged fragile (two discretisations can
    # agree on an early crossing that finer ones miss)
    fragile = any(w.kind is Concern.FRAGILE_PASSAGE for w in d.warnings) or ref.fragile
    assert abs(d.tau_D - ref.tau_D) <= d.errors.tau_D + ref.errors.tau_D or fragile


def test_fixed_discretisation_has_a_companion_and_no_estimate_has_none():
    case = Case(k=0.3, zeta=0.02)
    d = deploy(case, n_el=8, dtau=2e-3)
    assert d.info["n_el"] == 8 and d.info["companion"] == {"n_el": 4, "dtau": 4e-3}
    assert d.errors.tau_D > 0 and "3 |(n_el = 8" in d.errors.method
    one = deploy(case, n_el=8, dtau=2e-3, estimate=False)
    assert one.errors is None and one.tau_D == d.tau_D


@pytest.mark.slow
def test_refinement_stops_at_the_mesh_limit_with_a_warning():
    d = deploy(Case(k=0.3, zeta=0.02), tol=Accuracy(tau_D=1e-12, w_lock=1e-12, max_n_el=64))
    assert d.info["n_el"] == 64
    bar = [w for w in d.warnings if w.kind is Concern.ERROR_BAR]
    assert bar and "tol.max_n_el = 64" in bar[0].message


@pytest.mark.parametrize("tol, name", [(dict(tau_D=-1), "tol.tau_D"), (dict(w_lock=math.nan), "tol.w_lock"),
                                       (dict(max_n_el=1), "tol.max_n_el"), (dict(wall=0), "tol.wall")])
def test_accuracy_targets_are_validated(tol, name):
    with pytest.raises(ParameterError, match=name):
        Accuracy(**tol)


def test_k_below_the_solvers_resolution_is_refused_not_answered():
    # the driving torque k pi/2 sinks into the round-off of the elastic forces: tau_D was 1.979
    # at k = 1e-9 where the rigid limit is pi/2
    with pytest.raises(ParameterError, match=r"k = 1e-09 .*rigid"):
        deploy(Case(k=1e-9))
    assert main(["run", "--model", "exudyn", "--k", "1e-9"]) == 2
    d = deploy(Case(k=1e-4), n_el=8, dtau=1e-3)          # resolved: the rigid limit
    assert d.tau_D == pytest.approx(math.pi / 2, abs=1e-4)


def test_heavy_damping_locks_within_the_case_limit():
    """zeta = 0.97: the rigid boom locks at 11.9, the flexible one near 14; a fixed tau_max = 10
    read as no lock-up.  The limit is 3 damped rigid lock-up times."""
    case = Case(k=1.0, zeta=0.97)
    assert case.tau_limit(10.0) == pytest.approx(3 * (math.pi / 2 + math.asin(0.97)) / math.sqrt(1 - 0.97**2))
    d = deploy(case, n_el=4, dtau=2e-3, estimate=False)
    f4 = reduced_deploy(case, "f4")
    assert d.locked and f4.locked
    assert d.tau_D == pytest.approx(f4.tau_D, rel=0.05) and d.tau_D > 10
    short = deploy(case, n_el=4, dtau=2e-3, estimate=False, tau_max=10.0)
    assert short.status is Status.NO_LOCKUP


def test_fragile_first_passage_is_flagged_in_the_reduced_levels():
    # f4 at k = 1.177: theta turns back 0.006 rad below pi/2 at tau ~ 1.2 before it crosses
    d = reduced_deploy(Case(k=1.177), "f4")
    fragile = [w for w in d.warnings if w.kind is Concern.FRAGILE_PASSAGE]
    assert len(fragile) == 1 and 0 < fragile[0].margin < 0.01 and fragile[0].tau < d.tau_D
    h = d.histories
    i = np.argmin(np.abs(h.tau - fragile[0].tau))
    assert h.theta[i] == pytest.approx(math.pi / 2 - fragile[0].margin, abs=1e-6)
    # a passage that is not fragile carries no such warning
    assert not reduced_deploy(Case(k=0.1), "f4").warnings


def test_fragile_first_passage_is_flagged_in_the_full_model():
    # k = 10, zeta = 0: theta turns back just below pi/2 near tau = 0.31, then crosses at 0.53;
    # (32, 1e-3) and (64, 2.5e-4) cross at the first approach instead (tau_D = 0.314, 0.316)
    d = deploy(Case(k=10.0), n_el=32, dtau=5e-4, estimate=False)
    fragile = [w for w in d.warnings if w.kind is Concern.FRAGILE_PASSAGE]
    assert fragile and fragile[0].margin < 0.01 and fragile[0].tau < 0.35 < d.tau_D


def test_linear_level_with_a_free_hub_warns_that_it_keeps_no_momentum():
    case = Case(k=2.0, m_T=3.0, m_R=1.0)
    lin = reduced_deploy(case, "linear")
    assert lin.status is Status.NO_LOCKUP                    # the hub runs away
    cons = [w for w in lin.warnings if w.kind is Concern.CONSERVATION]
    assert cons and "y-momentum" in cons[0].message and "centripetal" in cons[0].message
    assert not reduced_deploy(case, "f4").warnings          # the consistent level keeps it
    assert not reduced_deploy(Case(k=2.0, m_T=3.0), "linear").warnings   # fixed hub: nothing to keep


def test_momentum_formula_is_the_derivations():
    case = Case(k=1.0, m_T=0.7, m_R=1.3)
    P = D.numeric(D.y_momentum("f2"), {D.m_T: case.m_T, D.m_R: case.m_R})
    rng = np.random.default_rng(1)
    for y in rng.normal(size=(5, 6)):
        assert y_momentum(case, y) == pytest.approx(float(P(*y)), rel=1e-12, abs=1e-12)


@pytest.mark.slow
def test_answers_at_large_k_do_not_depend_on_the_axial_stiffness():
    """At k = 100 the former fixed EA L^2/EI = 1e5 gave tau_D = 0.700 against 0.804 with 1e7-1e8;
    with the scaled one (k / 3e-6), 10x more moves the default answer by less than its error bars."""
    case = Case(k=30.0, zeta=0.02)
    assert axial_factor_for(30.0) == pytest.approx(1e7)
    a = deploy(case)
    b = deploy(case, n_el=a.info["n_el"], dtau=a.info["dtau"], axial_factor=10 * axial_factor_for(30.0))
    for q in ("tau_D", "w_lock"):
        assert abs(getattr(a, q) - getattr(b, q)) <= min(getattr(a.errors, q), getattr(b.errors, q)), q


def test_cli_prints_errors_and_warnings(capsys):
    assert main(["run", "--model", "exudyn", "--k", "3", "--n-el", "8", "--dtau", "2e-3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out["errors"]) >= {"tau_D", "w_lock", "theta_dot_lock", "v_lock", "M_R_peak", "method"}
    assert out["errors"]["tau_D"] > 0 and isinstance(out["warnings"], list)
    assert main(["run", "--model", "f4", "--k", "1.177"]) == 0
    assert "fragile first passage" in capsys.readouterr().out
