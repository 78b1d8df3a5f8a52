"""Physics of the ritz level: conservation laws, the memo's one-mode matrices, rigid limits,
convergence in N, agreement with the Exudyn model, the latch and the post-lock-up phase."""
import math
import subprocess
import sys

import numpy as np
import pytest

from boomdeploy import Case, ParameterError, Status
from boomdeploy.compare import get_engine
from boomdeploy.models import deploy as exudyn
from boomdeploy.reduced import closed_form as cf
from boomdeploy.reduced import deploy
from boomdeploy.reduced import ritz
from boomdeploy.reduced import ritz_equations as R
from boomdeploy.reduced.integrate import dense, deploy_compiled
from boomdeploy.reduced.levels import BY_NAME
from boomdeploy.reduced.solve import Tolerances

RITZ = BY_NAME["ritz"]
TIGHT = Tolerances(rtol=1e-11, atol=1e-13)
HUB = {"fixed": math.inf, "free": 0.7}


def trajectory(case, b, tol=TIGHT):
    """Every accepted step state of a deployment from rest (white box: the integrator's output)."""
    p = R.pack(case, b)
    _, ts, ys, Fs, _ = deploy_compiled(R.RITZ, p, np.zeros(2 * (b.n_modes + 2)), 0.0, tol.rtol, tol.atol,
                                       100.0, 1e3, 10**6, True)
    return p, ts, ys, Fs


@pytest.mark.parametrize("hub", RITZ.energy)
@pytest.mark.parametrize("N,n_g", [(3, None), (2, 5)])
def test_energy_is_conserved_without_the_damper(hub, N, n_g):
    """Undamped, the discrete Lagrangian conserves T + V to the integrator's error, for any N and
    any quadrature (n_g = 5 is far too coarse to be accurate, and still conserves it)."""
    case = Case(1.5, m_R=HUB[hub], m_T=0.5)
    p, ts, ys, _ = trajectory(case, R.basis(case.m_T, N, n_g))
    E = np.array([R.energy(y, p) for y in ys])
    assert E[0] == pytest.approx((math.pi / 2) ** 2 / 2, rel=1e-15)
    assert np.max(np.abs(E - E[0])) / E[0] < 1e-9
    assert np.max(np.abs(ys[:, 2:N + 2])) > 1e-3          # the boom did bend


def test_damper_dissipates_what_it_should():
    """With zeta > 0: E(tau) = E(0) - int 2 zeta theta'^2 dtau (trapezoid on the step points)."""
    case = Case(0.8, zeta=0.05)
    b = R.basis(case.m_T, 3)
    p, ts, ys, Fs = trajectory(case, b, Tolerances(rtol=1e-12, atol=1e-14))
    E = np.array([R.energy(y, p) for y in ys])
    fine = np.linspace(0, ts[-1], 20001)
    rate = dense(ts, ys, Fs, fine)[5]                 # theta' (state index N + 2)
    lost = np.trapezoid(2 * case.zeta * rate**2, fine)
    assert abs((E[0] - E[-1]) - lost) < 1e-7 * E[0]


@pytest.mark.skipif(not RITZ.momentum, reason="the registry says ritz keeps no momentum")
def test_free_hub_conserves_y_momentum():
    case = Case(0.6, m_R=0.7, m_T=0.5, zeta=0.02)
    p, ts, ys, _ = trajectory(case, R.basis(case.m_T, 4))
    P = np.array([R.y_momentum(y, p) for y in ys])
    assert np.max(np.abs(P)) < 1e-10 and abs(ys[-1, 1]) > 1e-2      # zero throughout, the hub moved


@pytest.mark.parametrize("theta", [0.0, 0.7, 1.4])
def test_one_cubic_mode_at_zero_deflection_gives_the_memos_matrices(theta):
    """With the memo's shape W = s^2 (3 - s)/2 (eq 1) as the one mode, the mass matrix at q = 0 is
    the memo's M of eq 3 and the bending stiffness its 3/k (Appendix): the memo's linear model is
    this model's linearisation, so eqs (12)-(13) are its frequencies."""
    case = Case(0.37, m_T=0.4, m_R=1.3)
    b = R.one_mode_basis(lambda s: -(3 * s - 1.5 * s**2), lambda s: -(3 - 3 * s), 12)     # psi = -W'
    y = np.zeros(6)
    y[0] = theta
    M = R.mass_matrix(y, R.pack(case, b))
    I = cf.Inertia.of(case)
    st = math.sin(theta)
    memo = np.array([[1, -I.I_tv * st, -I.I_tw], [-I.I_tv * st, I.I_vv, I.I_vw * st], [-I.I_tw, I.I_vw * st, I.I_ww]])
    assert np.allclose(M, memo, rtol=0, atol=1e-12)
    assert b.K[0, 0] == pytest.approx(3.0, rel=1e-13)
    M2 = M[np.ix_([0, 2], [0, 2])] if theta == 0.0 else None
    if M2 is not None:
        K2 = np.diag([1.0, b.K[0, 0] / case.k])
        om = np.sort(np.sqrt(np.linalg.eigvals(np.linalg.solve(M2, K2)).real))
        assert np.allclose(om, cf.coupled_frequencies(case), rtol=1e-9)


def test_clamped_modes_are_the_locked_booms_eigenmodes():
    """Fixed hub: the locked N-mode boom's first frequency is the clamped beam's beta_1^2 sqrt(H1/k)
    (eq 14) for any N, since the basis is made of its modes."""
    from boomdeploy.reduced.postlock import modes

    case = Case(0.1, m_T=1.0)
    exact = modes(case, 1).omega_1
    for N in (1, 3):
        assert ritz.locked_frequency(case, R.basis(case.m_T, N)) == pytest.approx(exact, rel=1e-10)


@pytest.mark.parametrize("zeta", [0.0, 0.02])
def test_rigid_limit_fixed_hub_is_the_damped_pendulum(zeta):
    """k -> 0: the boom stiffens, tau_D -> the rigid pendulum's (pi/2 + asin zeta)/sqrt(1 - zeta^2)."""
    errs = [abs(deploy(Case(k, zeta=zeta), "ritz", modes=2).tau_D - cf.rigid_tau_D(zeta)) for k in (1e-2, 1e-3)]
    assert errs[1] < errs[0] / 3 and errs[1] < 1e-3, errs


def test_rigid_limit_free_hub_is_the_rigid_first_integrals():
    case = lambda k: Case(k, m_R=1.0)          # noqa: E731
    exact = cf.rigid_lock(case(1.0))
    errs = [abs(deploy(case(k), "ritz", modes=2).tau_D - exact.tau_D) for k in (1e-2, 1e-3)]
    assert errs[1] < errs[0] / 3 and errs[1] < 1e-3, errs


def test_converges_in_N():
    """k = 1, zeta = 0.02: the distance to N = 8 falls with N; N = 4 is within 1e-4 (tau_D) and
    2e-4 (w_lock) of it (measured 5e-5, 8e-5; docs/ritz.md)."""
    case = Case(1.0, zeta=0.02)
    r = {N: deploy(case, "ritz", modes=N) for N in (1, 2, 4, 8)}
    d_tau = [abs(r[N].tau_D - r[8].tau_D) for N in (1, 2, 4)]
    d_w = [abs(r[N].w_lock - r[8].w_lock) for N in (1, 2, 4)]
    assert d_tau[0] > d_tau[1] > d_tau[2] and d_w[0] > d_w[1] > d_w[2]
    assert d_tau[2] < 1e-4 and d_w[2] < 2e-4


def test_quadrature_rule_is_converged():
    """n_quad(N) = 2N + 8 against twice as many points: tau_D, w_lock within 1e-9."""
    case = Case(1.0, zeta=0.02)
    for N in (1, 4):
        a = ritz.deploy(case, N, tol=TIGHT)
        b = ritz.deploy(case, N, tol=TIGHT, n_quad=2 * R.n_quad(N))
        assert abs(a.tau_D - b.tau_D) < 1e-9 and abs(a.w_lock - b.w_lock) < 1e-9


@pytest.mark.parametrize("zeta,tol", [(0.02, 1e-8), (0.0, 5e-5)])
def test_integration_tolerance_is_converged(zeta, tol):
    """The level's tolerances against rtol 1e-11 (measured 1.4e-9 / 9e-10 damped, 1.8e-5 / 2e-6
    undamped, where the release excites every mode), and at most 1 % of the truncation in N
    (N = 4 against 8) that they must not hide."""
    case = Case(1.0, zeta=zeta)
    a, b = deploy(case, "ritz"), deploy(case, "ritz", tol=TIGHT)
    c = deploy(case, "ritz", modes=2 * a.info["modes"], tol=TIGHT)
    for q in ("tau_D", "w_lock"):
        err, trunc = abs(getattr(a, q) - getattr(b, q)), abs(getattr(c, q) - getattr(b, q))
        assert err < tol and err < 1e-2 * trunc, (q, err, trunc)
    assert abs(a.histories.theta[-1] - math.pi / 2) < 1e-12


@pytest.mark.parametrize("k,m_R,tol_tau,tol_w", [(0.3, math.inf, 5e-4, 1e-3), (1.0, 1.0, 5e-4, 1e-3)])
def test_agrees_with_the_exudyn_model(k, m_R, tol_tau, tol_w):
    """Damped cases, Exudyn at n_el = 16, dtau = 1e-3 (its own error there: ~2e-4, docs/models.md)
    against ritz at N = 4 (measured differences 1.3e-4 / 2.7e-4 at k = 0.3, fixed hub; 1.4e-4 /
    5.4e-4 at k = 1, m_R = 1)."""
    case = Case(k, m_R=m_R, zeta=0.02)
    r, e = deploy(case, "ritz", modes=4), exudyn(case, n_el=16, dtau=1e-3, estimate=False)
    assert r.locked and e.locked
    assert abs(r.tau_D - e.tau_D) < tol_tau and abs(r.w_lock - e.w_lock) < tol_w
    assert abs(r.v_lock - e.v_lock) < tol_w


def test_latch_stops_the_root_and_keeps_the_allowed_momentum():
    case = Case(0.5, m_R=1.0, zeta=0.02)
    b = R.basis(case.m_T, 4)
    d = ritz.deploy(case, 4)
    y = np.array(d.info["state_lock"])
    y_plus, lost = ritz.latch(case, b, y)
    p = R.pack(case, b)
    assert y_plus[6] == 0.0 and lost > 0.0
    assert R.y_momentum(y_plus, p) == pytest.approx(R.y_momentum(y, p), abs=1e-12)
    # the momentum of every allowed motion (v and the modes) is kept: M x' is unchanged off theta
    M = R.mass_matrix(y, p)
    assert np.allclose((M @ y_plus[6:])[1:], (M @ y[6:])[1:], rtol=0, atol=1e-12)
    assert R.energy(y, p) - R.energy(y_plus, p) == pytest.approx(lost, rel=1e-9)


def test_post_lock_peak_converges_in_N_towards_the_full_model():
    """k = 0.1, zeta = 0.02, 1.5 periods: Exudyn's peak is 1.028 (docs/models.md, n_el >= 16);
    the ritz peaks approach it (measured 0.980 / 1.026 / 1.025 for N = 2 / 4 / 8)."""
    case = Case(0.1, zeta=0.02)
    peaks = {N: deploy(case, "ritz", modes=N, post_lock_periods=1.5).post_lock for N in (2, 4)}
    assert abs(peaks[4].M_R_peak - 1.028) < 0.01 < abs(peaks[2].M_R_peak - 1.028)
    pl = peaks[4]
    assert pl.window == pytest.approx(1.5 * 2 * math.pi / pl.info["omega_1"])
    assert np.max(np.abs(pl.M_R)) <= pl.M_R_peak * (1 + 1e-12)
    assert pl.tau[0] == pytest.approx(deploy(case, "ritz", modes=4).tau_D, abs=1e-12)


def test_options_and_errors_name_the_parameter():
    with pytest.raises(ParameterError, match="modes"):
        deploy(Case(1.0), "ritz", modes=0)
    with pytest.raises(ParameterError, match="modes"):
        deploy(Case(1.0), "f4", modes=3)
    with pytest.raises(ParameterError, match="modes"):
        get_engine("ritz:nodes=3")
    e = get_engine("ritz:modes=3")
    assert e.name == "ritz:modes=3" and e(Case(0.5)).model == "ritz:modes=3"
    assert get_engine("ritz").name == "ritz" and get_engine("ritz").key != e.key
    assert deploy(Case(1.0), "ritz", modes=2, tol=Tolerances(w_max=1e-3)).status is Status.FAILED


def test_registry_is_light():
    """Importing the registry, and building the CLI's parser from it, loads no numba, scipy, sympy."""
    code = ("import sys; import boomdeploy.reduced.levels; from boomdeploy.cli.parser import build_parser; build_parser(); "
            "print(','.join(m for m in ('numba', 'scipy', 'sympy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == ""


@pytest.mark.parametrize("k,tol", [(0.3, 1.3e-3), (2.0, 3e-4), (6.0, 3e-4)])
@pytest.mark.slow
def test_default_modes_meet_the_stated_accuracy(k, tol):
    """ritz.default_modes against N = 16 (damped): within 7.4e-4 / 1.2e-3 (tau_D / w_lock) at
    k = 0.3 with N = 2, within 3e-4 for 0.3 < k <= 10 (measured, docs/ritz.md)."""
    case = Case(k, zeta=0.02)
    d, ref = deploy(case, "ritz"), deploy(case, "ritz", modes=16)
    assert d.info["modes"] == ritz.default_modes(k) < 16
    assert abs(d.tau_D - ref.tau_D) < tol and abs(d.w_lock - ref.w_lock) < tol


def test_cli_runs_the_ritz_level(capsys):
    import json

    from boomdeploy.cli import main

    assert main(["run", "--model", "ritz", "--modes", "3", "--k", "0.5", "--zeta", "0.02", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    ref = deploy(Case(0.5, zeta=0.02), "ritz", modes=3)
    assert d["model"] == "ritz:modes=3" and d["tau_D"] == ref.tau_D and d["info"]["modes"] == 3
    for args in (["--model", "ritz", "--modes", "0"], ["--model", "f4", "--modes", "2"]):
        with pytest.raises(SystemExit) as e:
            raise SystemExit(main(["run", *args, "--k", "1"]))
        assert e.value.code == 2 and "--modes" in capsys.readouterr().err


def test_post_lock_default_modes_give_the_references_peak_moment():
    """With the post-lock phase asked for, the default N is at least POST_LOCK_MODES: at k = 0.1
    N = 2 (the deployment's default) gave M_R_peak 0.975 against the full model's 1.027 +- 0.006,
    outside certification's allowance; the default now lands inside it."""
    from boomdeploy.compare.certify import TOLERANCES
    from boomdeploy.compare.reference import load
    from boomdeploy.reduced import ritz as RZ

    ref = {r.name: r for r in load()}["fixed-mT1-k0.1-z0.02"]
    d = deploy(ref.case, "ritz", post_lock_periods=ref.post_lock_periods)
    assert d.info["modes"] == max(RZ.default_modes(ref.case.k), RZ.POST_LOCK_MODES)
    allowed = TOLERANCES["M_R_peak"].allowed(ref.M_R_peak, ref.errors.M_R_peak)
    assert abs(d.value("M_R_peak") - ref.M_R_peak) <= allowed
    assert deploy(ref.case, "ritz").info["modes"] == RZ.default_modes(ref.case.k)
