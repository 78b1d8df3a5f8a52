"""Physics checks of the post-lock-up modal solution (memo eq 14 with the derived BCs)."""
import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg as sl

from boomdeploy.case import Case, ParameterError
from boomdeploy.reduced import beam_fe
from boomdeploy.reduced import closed_form as cf
from boomdeploy.reduced import postlock as pl
from boomdeploy.reduced import deploy, lock_state

H1 = lambda case: 1.0 / 3.0 + case.m_T  # noqa: E731


def rigid_state(case):
    """The fig 9 dashed variant: the undamped rigid boom's state at lock-up (closed form)."""
    return pl.LockState.rigid(**dataclasses.asdict(cf.rigid_lock(case)))


def flexible_state(case):
    """A lock state with every field nonzero (deflected, vibrating, hub moving if it can)."""
    w = -0.03
    free = not case.fixed_hub
    return pl.LockState(tau_D=1.4, theta_dot=2.2, v=0.4 * free, v_dot=1.1 * free,
                        w=w, w_dot=0.35, u=-0.6 * w * w)


def quad(n_pan=400):
    x, wq = np.polynomial.legendre.leggauss(16)
    e = np.linspace(0.0, 1.0, n_pan + 1)
    h = np.diff(e)
    return ((e[:-1, None] + 0.5 * h[:, None] * (x + 1)).ravel(), (0.5 * h[:, None] * wq).ravel())


def mass_inner(case, fq, f0, f1, gq, g0, g1, wq):
    """<f, g> = int f g + m_T f(1) g(1) + m_R f(0) g(0), written out independently of the module."""
    out = (fq * gq) @ wq + case.m_T * f1 * g1
    return out if case.fixed_hub else out + case.m_R * f0 * g0


# ----------------------------------------------------------------------------------- modes


def test_clamped_free_classic_eigenvalues():
    case = Case(k=0.1, m_T=0.0)
    md = pl.modes(case, 3)
    assert md.n_rigid == 0
    np.testing.assert_allclose(md.beta, [1.8751, 4.6941, 7.8548], atol=1e-4)
    np.testing.assert_allclose(md.omega, md.beta**2 * math.sqrt(H1(case) / case.k), rtol=1e-14)


def hermite_fe(mu_R, mu_T, ne):
    """Independent check: cubic Hermite beam elements (reduced/beam_fe.py), end masses lumped."""
    K, M = beam_fe.matrices(mu_R, mu_T, ne)
    # the lowest eigenvalues of K x = lam M x lose digits to the conditioning of K (~ne^4);
    # the largest of M x = mu (K + M) x, mu = 1/(1 + lam), are accurate to round-off
    mu = sl.eigh(M, K + M, eigvals_only=True, subset_by_index=[len(K) - 7, len(K) - 1])
    return np.sort(1.0 / mu - 1.0)


@pytest.mark.parametrize("m_T,m_R", [(1.0, math.inf), (1.0, 1.0), (0.5, 0.2), (3.0, 10.0)])
def test_frequencies_match_finite_elements(m_T, m_R):
    """Ritz (consistent-mass FE) eigenvalues are upper bounds converging as h^4 to beta_n^4."""
    md = pl.modes(Case(k=0.1, m_T=m_T, m_R=m_R), 5)
    lam = md.beta[md.n_rigid:] ** 4
    errs = []
    for ne in (20, 40):
        fe = hermite_fe(m_R, m_T, ne)
        if md.n_rigid:
            assert md.beta[0] == 0.0 and abs(fe[0]) < 1e-8   # the rigid translation
            fe = fe[1:]
        errs.append((fe[:5] - lam) / lam)
    assert np.all(errs[1] > -1e-8)              # upper bounds (up to round-off)
    assert np.all(errs[1] < 2e-5)
    # h^4: halving h divides the error by ~16 (modes 2-5; mode 1 is at round-off already)
    assert np.all(errs[1][1:] < errs[0][1:] / 12)


@pytest.mark.parametrize("m_R", [math.inf, 1.0])
def test_modes_orthonormal_in_mass_and_stiffness(m_R):
    case = Case(k=0.3, m_T=1.0, m_R=m_R)
    md = pl.modes(case, 60)
    assert md.n_flexible == 60 and len(md.beta) == 60 + md.n_rigid
    s, wq = quad()
    phi, d2 = md.shape(s), md.curvature(s)
    p0, p1 = md.shape(0.0)[:, 0], md.shape(1.0)[:, 0]
    G = mass_inner(case, phi[:, None, :], p0[:, None], p1[:, None], phi[None], p0[None], p1[None],
                   wq)
    np.testing.assert_allclose(G, np.eye(len(G)), atol=1e-11)
    # int phi_n'' phi_m'' = beta^4 delta: the BCs are the natural ones of the energy functional
    Kst = (d2[:, None, :] * d2[None]) @ wq
    np.testing.assert_allclose(Kst / md.beta[-1] ** 4, np.diag(md.beta**4) / md.beta[-1] ** 4,
                               atol=1e-11)
    # the BCs themselves, at the nodes: W'(0) = 0, W''(1) = 0
    assert np.abs(md.derivative(0.0, 1)).max() < 1e-9 * md.beta[-1]
    assert np.abs(md.derivative(1.0, 2)).max() < 1e-9 * md.beta[-1] ** 2
    # shear conditions of the derived BCs, eigen form: phi'''(1) = -m_T beta^4 phi(1) ...
    np.testing.assert_allclose(md.derivative(1.0, 3)[:, 0], -case.m_T * md.beta**4 * p1,
                               atol=1e-9 * md.beta[-1] ** 3)
    if not case.fixed_hub:   # ... and phi'''(0) = +m_R beta^4 phi(0)
        np.testing.assert_allclose(md.derivative(0.0, 3)[:, 0], case.m_R * md.beta**4 * p0,
                                   atol=1e-9 * md.beta[-1] ** 3)


# ------------------------------------------------------------------------------- response


@pytest.mark.parametrize("m_R", [math.inf, 1.0])
def test_initial_conditions_reproduced(m_R):
    case = Case(k=0.1, m_T=1.0, m_R=m_R)
    st = flexible_state(case)
    s, wq = quad()
    W0, V0 = st.displacement(s), st.velocity(s)
    err_v, err_w = [], []
    for n in (20, 40):
        resp = pl.response(case, st, n)
        W, V = resp.fields(s, st.tau_D)
        # W0 satisfies the essential BCs: pointwise convergence, fast
        err_w.append(np.abs(W[0] - W0).max() / max(abs(st.w), abs(st.v)))
        err_v.append(math.sqrt(((V[0] - V0) ** 2) @ wq))
    # V0 has a root slope (-theta_dot) that the modes cannot have: it converges only in the
    # mean, with coefficients ~ 1/n^2, so the L2 error falls ~ N^-3/2
    assert err_v[1] < 0.45 * err_v[0]
    # W0 satisfies the essential BCs: uniform convergence, error ~ N^-4
    assert err_w[1] < 2e-9 and err_w[1] < err_w[0] / 10


def test_fixed_hub_rejects_hub_motion():
    with pytest.raises(ParameterError):
        pl.response(Case(k=0.1), pl.LockState(tau_D=1.0, theta_dot=1.0, v=0.1), 5)


def test_momentum_conserved_with_free_hub():
    """y-momentum <W_tau, 1> = int W_tau + m_T W_tau(1) + m_R W_tau(0) is conserved only with the
    derived shear BCs (the memo's printed ones conserve int W_tau - (m_T W_tau(1) + m_R W_tau(0))/2)."""
    case = Case(k=0.1, m_T=1.0, m_R=0.7)
    st = flexible_state(case)
    s, wq = quad()
    P0 = mass_inner(case, st.velocity(s), st.velocity(0.0), st.velocity(1.0), 1.0, 1.0, 1.0, wq)
    resp = pl.response(case, st, 40)
    tau = st.tau_D + np.linspace(0.0, 3.0, 7)
    _, V = resp.fields(s, tau)
    _, Ve = resp.fields(np.array([0.0, 1.0]), tau)
    P = V @ wq + case.m_T * Ve[:, 1] + case.m_R * Ve[:, 0]
    np.testing.assert_allclose(P, P0, rtol=1e-11, atol=1e-12)
    assert abs(P0) > 0.1  # a non-trivial check


@pytest.mark.parametrize("m_R", [math.inf, 1.0])
def test_energy_conserved_and_equal_to_initial(m_R):
    """E = 1/2 <W_tau, W_tau> + 1/2 (H1/k) int W''^2 ds (units mbar_B L^2 omega_p^2)."""
    case = Case(k=0.1, m_T=1.0, m_R=m_R)
    st = flexible_state(case)
    s, wq = quad()
    se = np.array([0.0, 1.0])

    def energy(resp, tau):
        _, V = resp.fields(s, tau)
        _, Ve = resp.fields(se, tau)
        C, _ = resp.fields(s, tau, j=2)
        kin = V**2 @ wq + case.m_T * Ve[:, 1] ** 2
        if not case.fixed_hub:
            kin = kin + case.m_R * Ve[:, 0] ** 2
        return 0.5 * kin + 0.5 * H1(case) / case.k * (C**2 @ wq)

    # initial energy straight from the lock-up fields (W0'' = w (3 - 3 s))
    V0 = st.velocity(s)
    kin0 = mass_inner(case, V0, st.velocity(0.0), st.velocity(1.0), V0, st.velocity(0.0),
                      st.velocity(1.0), wq)
    E0 = 0.5 * kin0 + 0.5 * H1(case) / case.k * ((st.w * (3 - 3 * s)) ** 2 @ wq)
    gaps = []
    for n in (15, 60):
        resp = pl.response(case, st, n)
        tau = st.tau_D + np.linspace(0.0, 2.5, 6)
        E = energy(resp, tau)
        np.testing.assert_allclose(E, E[0], rtol=1e-10)
        gaps.append((E0 - E[0]) / E0)
    # projection keeps less energy than the fields carry (Bessel); the kinetic tail ~ N^-3
    assert 0 < gaps[1] < gaps[0] / 40
    assert gaps[1] < 5e-7


# ---------------------------------------------------------------------- rigid-deploy variant


@pytest.mark.parametrize("m_R", [math.inf, 1.0])
def test_rigid_deploy_peak_scales_as_sqrt_k(m_R):
    """W0 uniform, V0 linear in s, both independent of k; beta_n independent of k; so
    M_R = sqrt(k) F(sqrt(H1/k) (tau - tau_D)) and the peak over a window of fixed periods ~ sqrt(k)."""
    peaks = []
    ks = (0.01, 0.1, 1.0)
    for k in ks:
        case = Case(k=k, m_T=1.0, m_R=m_R)
        st = rigid_state(case)
        assert st.w == st.w_dot == st.u == 0.0
        peaks.append(pl.post_lock(case, st, n_modes=30, periods=2).M_R_peak)
    ratio = np.array(peaks) / np.sqrt(ks)
    np.testing.assert_allclose(ratio, ratio[0], rtol=1e-9)


def test_peak_converges_like_one_over_n():
    """The -s theta_dot initial velocity gives W''(0) terms ~ 1/n^2: the peak error ~ C/N."""
    case = Case(k=0.1, m_T=1.0)
    st = rigid_state(case)
    ns = (10, 20, 40, 80, 160)
    p = np.array([pl.post_lock(case, st, n_modes=n).info["M_R_peak_sum"] for n in ns])
    d = np.diff(p)
    assert np.all(d > 0)                       # approached from below, monotonically
    np.testing.assert_allclose(d[1:] / d[:-1], 0.5, atol=0.1)   # halves per doubling: 1/N


@pytest.mark.parametrize("case, state", [
    (Case(k=0.1, m_T=1.0), "rigid"), (Case(k=0.2, m_T=2.0), "flexible"), (Case(k=0.5, m_T=5.0), "flexible"),
    (Case(k=0.1, m_T=1.0, m_R=1.0), "flexible"), (Case(k=1.0, m_T=0.25, m_R=0.5), "flexible")])
@pytest.mark.slow
def test_default_modes_meet_the_tolerance_against_many_modes(case, state):
    """Without n_modes the peak is within MODAL_TOL of the converged one (the Richardson value of
    the 320- and 640-mode sums where the sequence is monotone, else the 640-mode sum), and its
    stated error bounds the true one."""
    st = rigid_state(case) if state == "rigid" else flexible_state(case)
    default = pl.post_lock(case, st)
    fine = pl.post_lock(case, st, n_modes=480)
    truth = fine.M_R_peak
    err = abs(default.M_R_peak - truth)
    assert err <= pl.MODAL_TOL * truth
    assert err <= default.info["M_R_peak_error"] + fine.info["M_R_peak_error"]
    assert default.info["n_modes"] <= pl.N_MODES_MAX


def test_extrapolation_only_where_the_sequence_is_monotone():
    # fixed hub: C/N from below, so Richardson; free hub m_R = 1 from the f4 lock-up state: the
    # sums of 15, 30, 60, 120 modes rise, rise, fall (the modes beat), so the plain sum
    fixed = pl.post_lock(Case(k=0.2, m_T=2.0), flexible_state(Case(k=0.2, m_T=2.0)), n_modes=120)
    free_case = Case(k=0.1, m_T=1.0, m_R=1.0)
    free = pl.post_lock(free_case, lock_state(deploy(free_case, "f4")), n_modes=120)
    assert fixed.info["extrapolated"] and fixed.M_R_peak > fixed.info["M_R_peak_sum"]
    assert not free.info["extrapolated"] and free.M_R_peak == free.info["M_R_peak_sum"]


def test_post_lock_result_window_and_peak():
    case = Case(k=0.2, m_T=1.0, m_R=1.0)
    st = flexible_state(case)
    r = pl.post_lock(case, st, n_modes=20, periods=1.5, n_points=501)
    om1 = pl.modes(case, 1).omega_1
    assert r.window == pytest.approx(1.5 * 2 * math.pi / om1, rel=1e-12)
    assert r.tau[0] == st.tau_D and r.tau[-1] == pytest.approx(st.tau_D + r.window)
    # M_R(tau_D) is the curvature of the projected initial shape: w W_dep''(0) = 3 w
    assert r.M_R[0] == pytest.approx(3 * st.w, rel=1e-3)
    # the peak is at least the sampled maximum, and attained where reported
    plain = r.info["M_R_peak_sum"]
    assert plain >= np.abs(r.M_R).max()
    resp = pl.response(case, st, 20)
    assert abs(resp.root_moment(r.info["tau_peak"])[0]) == pytest.approx(plain, rel=1e-12)
    # brute force on a very fine grid never beats the plain sum's peak
    t = np.linspace(st.tau_D, st.tau_D + r.window, 200001)
    assert np.abs(resp.root_moment(t)).max() <= plain * (1 + 1e-12)


def test_a_results_value_reads_the_peak_moment_from_its_post_lock_phase():
    """Deployment.value(q): the scalar fields by name, M_R_peak from the post-lock phase (nan when
    the run had none), as the reference table, certification and error bars read them."""
    from boomdeploy.reduced.run import deploy as reduced_deploy

    case = Case(1.0, zeta=0.02)
    r = reduced_deploy(case, "f4", post_lock_periods=1.0)
    assert r.value("tau_D") == r.tau_D and r.value("w_lock") == r.w_lock
    assert r.value("M_R_peak") == r.post_lock.M_R_peak > 0
    assert math.isnan(reduced_deploy(case, "f4").value("M_R_peak"))
