"""Physics of the reduced levels: closed forms, rigid limits, conservation laws, statuses."""
import hashlib
import math
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from boomdeploy import Case, ParameterError, Status
from boomdeploy.reduced import closed_form as cf
from boomdeploy.reduced import derivation as D
from boomdeploy.reduced.levels import REGISTRY
from boomdeploy.reduced.solve import Tolerances, deploy, rhs

DERIVED = [lv for lv in REGISTRY if lv.equations == "derived" and not lv.printed]
from scipy.integrate import solve_ivp


def test_linear_level_is_eqs_10_11_with_a_fixed_hub():
    for k in (0.05, 0.9, 3.0, 50.0):
        case = Case(k)
        exact = cf.LinearSolution.of(case)
        d = deploy(case, "linear")
        h = d.histories
        assert d.status is Status.LOCKED
        assert abs(d.tau_D - exact.tau_D()) < 1e-9
        assert np.max(np.abs(h.theta - exact.theta(h.tau))) < 1e-8
        assert np.max(np.abs(h.w - exact.w(h.tau))) < 1e-8


def test_printed_eq_11_breaks_the_initial_condition():
    """Errata E5: the printed eq (11) gives w(0) != 0; the derived one gives 0."""
    sol = cf.LinearSolution.of(Case(1.0))
    assert abs(sol.w(0.0)) < 1e-14
    assert abs(sol.printed_w(0.0)) > 1.0


@pytest.mark.parametrize("zeta", [0.0, 0.02, 0.3])
def test_rigid_boom_fixed_hub_is_the_exact_damped_pendulum(zeta):
    d = deploy(Case(0.5, zeta=zeta), "rigid")
    assert abs(d.tau_D - cf.rigid_tau_D(zeta)) < 1e-9
    assert np.max(np.abs(d.histories.theta - cf.rigid_theta(d.histories.tau, zeta))) < 1e-9
    # the printed eq (8) is the root of an approximate theta_r: off by asin(zeta)/sqrt(1 - zeta^2)
    assert abs(cf.printed_rigid_tau_D(zeta) - d.tau_D) == pytest.approx(
        math.asin(zeta) / math.sqrt(1 - zeta**2), abs=1e-9)


@pytest.mark.parametrize("m_R", [0.1, 1.0, 10.0, math.inf])
def test_rigid_boom_matches_its_first_integrals(m_R):
    case = Case(1.0, m_R=m_R)
    d, exact = deploy(case, "rigid"), cf.rigid_lock(case)
    v_dot = d.info["state_lock"][4]
    assert np.allclose([d.tau_D, d.theta_dot_lock, d.v_lock, v_dot],
                       [exact.tau_D, exact.theta_dot, exact.v, exact.v_dot], rtol=0, atol=1e-9)


def test_flexible_levels_tend_to_the_rigid_boom_as_k_vanishes():
    """k -> 0: the flexural frequency goes to infinity and tau_D -> pi/2 (fixed hub)."""
    for level in ("linear", "f2", "f3", "f4"):
        errs = [abs(deploy(Case(k), level).tau_D - math.pi / 2) for k in (1e-2, 1e-3)]
        assert errs[1] < errs[0] / 3 and errs[1] < 1e-3, (level, errs)


def test_frequency_limits_need_I_ww_in_eq_6():
    """Errata E2: omega_1 -> omega_w and omega_2/sqrt(3/k) -> omega* only with omega_w = sqrt(3/(k I_ww))."""
    I = cf.Inertia.of(Case(1.0))
    w_star = math.sqrt(I.I_ww / (I.I_ww - I.I_tw**2))
    big, small = Case(1e6), Case(1e-6)
    w1, w2 = cf.coupled_frequencies(big)
    assert w1 / cf.uncoupled_frequencies(big)[2] == pytest.approx(1.0, rel=1e-4)
    assert w2 == pytest.approx(w_star, rel=1e-4)
    assert math.sqrt(3 / big.k) / w1 == pytest.approx(math.sqrt(I.I_ww), rel=1e-4)  # printed eq (6) is off
    w1, w2 = cf.coupled_frequencies(small)
    assert w1 == pytest.approx(1.0, rel=1e-4)
    assert w2 / cf.uncoupled_frequencies(small)[2] == pytest.approx(w_star, rel=1e-4)


def test_coupled_frequencies_are_the_eigenvalues_of_eq_9():
    case = Case(0.37, m_T=0.4)
    I = cf.Inertia.of(case)
    M = np.array([[1, -I.I_tw], [-I.I_tw, I.I_ww]])
    K = np.diag([1, 3 / case.k])
    ev = np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(M, K)).real))
    assert np.allclose(ev, cf.coupled_frequencies(case), rtol=1e-12)


def _energy_drift(level, case, tau_end):
    E = D.energy(level, case.fixed_hub)
    params = {D.k: case.k, D.zeta: case.zeta, D.m_T: case.m_T, D.m_R: 0 if case.fixed_hub else case.m_R}
    Ef = D.numeric(E, params)
    sol = solve_ivp(rhs(level, case), (0, tau_end), np.zeros(6), method="DOP853", rtol=1e-11, atol=1e-13,
                    dense_output=True)
    t = np.linspace(0, tau_end, 400)
    e = Ef(*sol.sol(t))
    return np.max(np.abs(e - e[0])) / abs(e[0])


@pytest.mark.parametrize("level,hub", [(lv.name, hub) for lv in DERIVED for hub in ("fixed", "free")])
def test_lagrangian_levels_conserve_energy(level, hub):
    """Every (level, hub) the registry says conserves energy does; the others have no energy."""
    case = Case(1.5, m_R=math.inf if hub == "fixed" else 2.0)
    if hub not in next(lv for lv in DERIVED if lv.name == level).energy:
        if level in ("f1", "f3"):
            return                    # no Lagrangian at all: their drift is the next test
        with pytest.raises(ValueError):
            D.energy(level, case.fixed_hub)
        return
    assert _energy_drift(level, case, 4.0) < 1e-8


def test_inconsistent_levels_do_not_conserve_energy():
    """f1 and f3 keep a w-row term without its theta-row partner: energy drifts (memo's point)."""
    E_f2 = D.energy("f2", True)
    stiffness = {"f1": 0.03, "f3": 0.8}               # f1 blows up beyond k ~ 0.02
    assert set(stiffness) == {lv.name for lv in DERIVED if not lv.energy}
    for level, k in stiffness.items():
        sol = solve_ivp(rhs(level, Case(k)), (0, 1.5), np.zeros(6), method="DOP853", rtol=1e-11,
                        atol=1e-13, dense_output=True)
        params = {D.k: k, D.zeta: 0, D.m_T: 1.0, D.m_R: 0}
        Ef = D.numeric(E_f2, params)
        e = Ef(*sol.sol(np.linspace(0, 1.5, 200)))
        assert np.max(np.abs(e - e[0])) / abs(e[0]) > 1e-3, level


@pytest.mark.parametrize("level", [lv.name for lv in DERIVED if lv.momentum])
def test_free_hub_conserves_y_momentum(level):
    case = Case(0.6 if level != "f1" else 0.01, m_R=0.7, m_T=0.5)   # f1 blows up beyond k ~ 0.02
    p = D.y_momentum(level)
    params = {D.m_T: case.m_T, D.m_R: case.m_R}
    pf = D.numeric(p, params)
    d = deploy(case, level)
    assert d.locked
    sol = solve_ivp(rhs(level, case), (0, d.tau_D), np.zeros(6), method="DOP853", rtol=1e-11, atol=1e-13,
                    dense_output=True)
    y = sol.sol(np.linspace(0, d.tau_D, 300))
    assert np.max(np.abs(pf(*y))) < 1e-9
    assert abs(d.v_lock) > 1e-2      # the hub did move


def test_printed_eq_7_loses_y_momentum():
    """Errata E4: eq (7) as printed lacks -I_tv theta'^2 cos(theta) in its v row."""
    case = Case(1.0, m_R=0.5)
    pf = D.numeric(D.y_momentum("rigid"), {D.m_T: 1.0, D.m_R: 0.5})
    sol = solve_ivp(rhs("rigid-printed", case), (0, 1.5), np.zeros(6), method="DOP853", rtol=1e-11, atol=1e-13)
    assert np.max(np.abs(pf(*sol.y))) > 0.1


def test_tolerance_convergence_of_the_lock_up_event():
    case = Case(2.0)
    a = deploy(case, "f4", Tolerances(rtol=1e-10, atol=1e-12))
    b = deploy(case, "f4", Tolerances(rtol=1e-13, atol=1e-15))
    assert abs(a.tau_D - b.tau_D) < 1e-9 and abs(a.w_lock - b.w_lock) < 1e-9
    assert abs(a.histories.theta[-1] - math.pi / 2) < 1e-12


def test_memo_limits_of_the_linear_and_f4_levels():
    """Large k: linear tau_D -> about 0.2 and w/L -> about 1.6; f4 w/L -> about 1.25 (memo text)."""
    lin, f4 = deploy(Case(100.0), "linear"), deploy(Case(100.0), "f4")
    assert 0.15 < lin.tau_D < 0.25 and 1.55 < lin.w_lock < 1.65
    assert 1.2 < abs(f4.w_lock) < 1.3


def test_statuses_are_never_silent_nan():
    blow = deploy(Case(1.0), "f1")
    assert blow.status is Status.FAILED and "blow-up" in blow.reason and math.isnan(blow.tau_D)
    grow = deploy(Case(1.0), "f1", Tolerances(w_max=0.5))
    assert grow.status is Status.FAILED and "exceeded 0.5" in grow.reason
    never = deploy(Case(0.1), "f4", Tolerances(tau_max=1.0))
    assert never.status is Status.NO_LOCKUP and "tau_max" in never.reason
    assert never.histories.tau[-1] == pytest.approx(1.0)
    ok = deploy(Case(0.1), "f4")
    assert ok.status is Status.LOCKED and np.all(np.isfinite(ok.histories.w))


@pytest.mark.parametrize("kwargs,name", [({"rtol": 0}, "rtol"), ({"tau_max": float("nan")}, "tau_max"),
                                         ({"w_max": -1}, "w_max")])
def test_bad_tolerances_name_the_parameter(kwargs, name):
    with pytest.raises(ParameterError, match=name):
        Tolerances(**kwargs)


def test_unknown_level_is_refused():
    with pytest.raises(ParameterError, match="model"):
        deploy(Case(1.0), "f5")


@pytest.mark.parametrize("level,k,m_R", [("f4", 1.0, math.inf), ("f4", 0.05, 1.0), ("f3", 3.0, math.inf),
                                         ("f2", 0.5, 2.0), ("linear", 10.0, 0.5)])
def test_compiled_integrator_matches_a_tight_reference(level, k, m_R):
    """The speed must not cost accuracy: tau_D and w_lock within 1e-8 of solve_ivp at rtol 1e-12."""
    case = Case(k, m_R=m_R)
    ev = lambda t, y: y[0] - math.pi / 2  # noqa: E731
    ev.terminal, ev.direction = True, 1
    ref = solve_ivp(rhs(level, case), (0, 100), np.zeros(6), method="DOP853", rtol=1e-12, atol=1e-14, events=ev)
    d = deploy(case, level)
    assert abs(d.tau_D - ref.t_events[0][0]) < 1e-8
    assert abs(d.w_lock - ref.y_events[0][0][2]) < 1e-8
    assert abs(d.v_lock - ref.y_events[0][0][1]) < 1e-8


def test_one_mode_flexural_frequency_is_27_percent_high_in_the_pinned_limit():
    """m_T -> inf, k -> 0: omega_2 should be the pinned-pinned beam's, pi^2 sqrt(H1/k); the cubic
    shape with the tip held has Rayleigh quotient 3 / (2/105) = 157.5 > pi^4 (docs/reproduce.md)."""
    s = sp.Symbol("s")
    shape = s**2 * (3 - s) / 2 - s
    rq = sp.integrate(sp.diff(shape, s, 2) ** 2, (s, 0, 1)) / sp.integrate(shape**2, (s, 0, 1))
    assert rq == sp.Rational(315, 2)
    case = Case(1e-6, m_T=1e4)
    exact = math.pi**2 * math.sqrt((1 / 3 + case.m_T) / case.k)
    assert cf.coupled_frequencies(case)[1] / exact == pytest.approx(math.sqrt(157.5) / math.pi**2, rel=1e-4)


def test_heavy_damping_crossing_is_resolved_or_refused():
    """zeta -> 1: theta creeps to pi/2; a crossing the integrator resolves matches the exact damped
    value, one it cannot resolve is refused with a reason instead of a round-off tau_D."""
    ok = deploy(Case(1.0, zeta=0.99), "rigid")
    assert ok.locked and abs(ok.tau_D - cf.rigid_tau_D(0.99)) < 1e-4
    creep = deploy(Case(1.0, zeta=0.999), "rigid")
    assert creep.status is Status.FAILED and "undetermined" in creep.reason and math.isnan(creep.tau_D)


def test_singular_mass_matrix_is_a_failure_with_its_reason():
    """m_T = 1e16 makes eq 3's mass matrix singular in floats (its determinant is ~0.019 / m_T of
    its entries): a Case refuses m_T above 1e8 by name, and the solver, given such parameters below
    the Case, still says what went wrong."""
    from boomdeploy import ParameterError
    from boomdeploy.reduced.solve import SYSTEM_ID, integrate_deployment

    with pytest.raises(ParameterError, match="m_T must be at most 1e.08"):
        Case(1.0, m_T=1e16)
    p = np.array([1.0, 0.0, 1e16, 0.0])           # k, zeta, m_T, m_R (fixed hub)
    d = integrate_deployment(Case(1.0), "f4", SYSTEM_ID[("f4", True)], p, 6, Tolerances(), lambda y: y[:3]).result
    assert d.status is Status.FAILED and "singular" in d.reason


def test_first_passage_does_not_depend_on_the_step_size():
    """A ripple of theta may cross pi/2 inside one step and come back; the integrator looks inside
    each step, so large steps (rtol 1e-6) find the same first crossing as tiny ones (rtol 1e-12)."""
    for level in ("linear", "f4"):
        for k in np.geomspace(0.01, 3, 40):
            loose = deploy(Case(k), level, Tolerances(rtol=1e-6, atol=1e-8))
            tight = deploy(Case(k), level, Tolerances(rtol=1e-12, atol=1e-14))
            assert loose.locked and tight.locked
            assert abs(loose.tau_D - tight.tau_D) < 1e-3, (level, k, loose.tau_D, tight.tau_D)


def test_compiled_cache_is_emptied_when_the_right_hand_sides_change(tmp_path):
    """numba keys integrate.py's disk cache on that file alone; the hash of the modules it inlines
    (ritz_equations.py, _generated.py) is kept beside it, and another hash empties the cache."""
    from types import SimpleNamespace

    from boomdeploy.reduced import integrate as I

    flushed = []
    fake = SimpleNamespace(_cache=SimpleNamespace(flush=lambda: flushed.append(1)))
    stamp = tmp_path / "integrate.callees.sha256"
    assert I.flush_stale([fake], stamp, "a") and flushed == [1]        # no stamp yet: flushed
    assert not I.flush_stale([fake], stamp, "a") and flushed == [1]    # unchanged sources: kept
    assert I.flush_stale([fake], stamp, "b") and flushed == [1, 1]     # an edit: flushed again
    real = I.deploy_compiled._cache
    assert (Path(real.cache_path) / "integrate.callees.sha256").read_text() == \
        hashlib.sha256(b"".join((Path(I.__file__).parent / f).read_bytes()
                                for f in ("_generated.py", "ritz_equations.py"))).hexdigest()


def test_the_lock_up_state_is_the_results_and_u_follows_the_registry():
    """deploy_phase hands the post-lock-up phase the state at lock-up as a record: theta = pi/2 and
    the result's w_lock, theta'_lock, v_lock; the axial tip displacement of the start (eq 14) is
    u = -(3/5) w^2 (eq 2) exactly at the levels the registry calls inextensible (f4 and its printed
    form), 0 elsewhere."""
    from boomdeploy.reduced import level, lock_state
    from boomdeploy.reduced.solve import deploy_phase

    case = Case(1.0, m_T=0.5, m_R=2.0, zeta=0.05)
    for name in ("linear", "f3", "f4", "f4-printed"):
        phase = deploy_phase(case, name)
        d, y = phase.result, phase.state
        assert d.locked and y.shape == (6,)
        assert y[0] == pytest.approx(np.pi / 2, abs=1e-9)
        assert (y[1], y[2], y[3]) == (d.v_lock, d.w_lock, d.theta_dot_lock)
        u = lock_state(d).u
        assert u == (-0.6 * d.w_lock ** 2 if name.startswith("f4") else 0.0)
        assert level(name).inextensible == name.startswith("f4")
    assert deploy_phase(Case(1.0), "f4", Tolerances(tau_max=0.1)).state is None    # not locked: no state
