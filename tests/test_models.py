"""Physics checks of the Exudyn boom model (coarse meshes, short runs)."""
import math

import numpy as np
import pytest
from scipy.linalg import null_space
from scipy.optimize import brentq

from boomdeploy import Case, ParameterError, Status
from boomdeploy.result import Failure, RunFailure
from boomdeploy.models import Latch, build_model, deploy, spec
from boomdeploy.models import run, solver


def memo_linear(k, m_T):
    """omega_1, b and the first root of theta = pi/2 of the memo's linear closed form, eqs (10)-(13)."""
    H1, H2, H3 = 1 / 3 + m_T, 33 / 140 + m_T, 11 / 40 + m_T
    Iww, Itw = H2 / H1, H3 / H1
    a, r = Iww + 3 / k, math.sqrt((Iww - 3 / k) ** 2 + 12 / k * Itw**2)
    w1, w2 = (math.sqrt((a + sg * r) / (2 * (Iww - Itw**2))) for sg in (-1, 1))
    Om = w1 / w2
    b = (w1**2 - Om**2) / (1 - Om**2)

    def f(t):
        return math.pi / 2 * (1 - b * math.cos(w1 * t) - (1 - b) * math.cos(w2 * t)) - math.pi / 2

    ts = np.linspace(1e-9, 4, 40001)
    i = int(np.argmax(np.array([f(t) for t in ts]) >= 0))
    return w1, b, brentq(f, ts[i - 1], ts[i])


def test_spring_drives_theta_from_zero_to_pi_over_2():
    d = deploy(Case(k=0.05), n_el=4, dtau=2e-3)
    h = d.histories
    assert d.status is Status.LOCKED
    assert h.tau[0] == 0 and h.theta[0] == 0
    assert 0 < h.theta[5] < 0.1                       # it starts turning towards +x
    assert h.theta[-1] == pytest.approx(math.pi / 2, abs=1e-12)
    assert np.all(h.theta[:-1] < math.pi / 2)         # the first passage, not a later one
    assert d.theta_dot_lock > 0


def rigid_tau_D(zeta):
    """First root of theta = pi/2 for theta'' + 2 zeta theta' + theta = pi/2 from rest (memo eq 7).

    theta = pi/2 [1 - e^(-zeta tau) (cos wd tau + zeta/wd sin wd tau)], wd = sqrt(1 - zeta^2), so
    tau_D = (pi/2 + asin zeta) / wd.  The memo's eq (8), pi / (2 wd), drops the sine term (its
    theta_r does not start at rest); the two agree only for zeta = 0.
    """
    return (math.pi / 2 + math.asin(zeta)) / math.sqrt(1 - zeta**2)


def test_rigid_limit_undamped_and_damped():
    for zeta in (0.0, 0.2):
        d = deploy(Case(k=1e-3, zeta=zeta), n_el=4, dtau=1e-3)
        assert d.tau_D == pytest.approx(rigid_tau_D(zeta), abs=2e-3)
        assert abs(d.w_lock) < 1e-3
    # with damping the flexural ripple is gone and the lock-up rate is the rigid one too
    wd = math.sqrt(1 - 0.2**2)
    assert d.theta_dot_lock == pytest.approx(
        math.pi / 2 * math.exp(-0.2 * d.tau_D) * math.sin(wd * d.tau_D) / wd, rel=1e-2)
    assert rigid_tau_D(0.2) - math.pi / (2 * math.sqrt(1 - 0.04)) > 0.2   # eq (8) is off


def test_lockup_instant_is_found_to_full_precision():
    d = deploy(Case(k=0.3, zeta=0.02), n_el=4, dtau=5e-3)
    assert abs(d.info["lockup_residual"]) < 1e-12
    # the crossing is inside a step, not at the end of the step that passed it
    assert 0 < d.info["lockup_last_step"] < 5e-3
    assert d.histories.tau[-1] == d.tau_D
    assert not math.isclose(d.tau_D / 5e-3, round(d.tau_D / 5e-3), abs_tol=1e-6)


def test_y_momentum_conserved_with_free_hub():
    model = build_model(spec(Case(k=0.5, m_R=0.7), n_el=4))
    ss = run.settings(2e-3, 0.0, 1.4, 0.8, scenario=model.scenario, from_rest=True)
    M = model.mbs.ComputeLinearizedSystem(ss)[0]
    u_y = np.zeros(M.shape[0])          # rigid translation of the whole system along y
    for node in model.boom.nodes:
        u_y[model.node_indices(node)[1]] = 1.0
    u_y[model.hub_y_index] = 1.0
    P, hub = [], []

    def record(mbs, t):
        v = mbs.systemData.GetODE2Coordinates_t()
        P.append(u_y @ M @ v)
        hub.append(M[model.hub_y_index, model.hub_y_index] * v[model.hub_y_index])
        return True

    model.mbs.SetPostStepUserFunction(record)
    assert solver.solve(model, ss) is None
    assert max(abs(np.array(hub))) > 0.1                 # the hub does move
    assert max(abs(np.array(P))) < 1e-9 * max(abs(np.array(hub)))


def test_half_model_equals_full_model():
    case = Case(k=0.5, m_R=1.5, zeta=0.02)
    half = deploy(case, n_el=4, dtau=2e-3, post_lock_periods=1.0)
    full = deploy(case, n_el=4, dtau=2e-3, post_lock_periods=1.0, full=True)
    for name in ("tau_D", "w_lock", "theta_dot_lock", "v_lock"):
        assert getattr(full, name) == pytest.approx(getattr(half, name), rel=1e-7, abs=1e-9)
    assert abs(half.v_lock) > 0.01
    assert full.post_lock.M_R_peak == pytest.approx(half.post_lock.M_R_peak, rel=1e-6)


def test_plastic_latch_stops_root_rotation_and_keeps_admissible_momentum():
    model = build_model(spec(Case(k=0.5, m_R=1.0), n_el=6))
    ss = run.settings(2e-3, 0.0, 1.2, 0.8, scenario=model.scenario, from_rest=True)
    assert solver.solve(model, ss) is None       # a deploying state: root turning, boom bent
    q, v = (np.array(x) for x in model.coordinates())
    assert model.outputs(q, v)[1] > 0.5
    v_plus, e_lost = run.latch(model, q, v, ss)
    M, _, _, Ct = model.mbs.ComputeLinearizedSystem(ss, returnConstraintJacobian=True)[:4]
    G = np.asarray(Ct).T
    G = G[np.abs(G).sum(axis=1) > 0]
    assert abs(model.outputs(q, v_plus)[1]) < 1e-12          # the root no longer turns
    assert np.max(np.abs(G @ v_plus)) < 1e-12                # every constraint is met
    U = null_space(G)                                        # motions the lock allows
    np.testing.assert_allclose(U.T @ M @ v_plus, U.T @ M @ v, atol=1e-12)
    u_y = np.zeros_like(v)
    for node in model.boom.nodes:
        u_y[model.node_indices(node)[1]] = 1.0
    u_y[model.hub_y_index] = 1.0
    assert u_y @ M @ v_plus == pytest.approx(u_y @ M @ v, abs=1e-12)
    ke = lambda x: 0.5 * x @ M @ x
    assert e_lost > 0 and ke(v) - ke(v_plus) == pytest.approx(e_lost, rel=1e-9)


def test_latch_energy_loss_shrinks_with_refinement():
    losses = [deploy(Case(k=0.2), n_el=n, dtau=2e-3).info["latch_energy_lost"] for n in (2, 4, 8)]
    assert losses[0] > losses[1] > losses[2] > 0


@pytest.mark.parametrize("latch, last", [(Latch(), 5e-3), (Latch(50.0, 0.0), 1e-2)])
def test_two_root_moments_agree(latch, last):
    """EI kappa at the root and the moment the latch applies there (rigid, or an undamped spring:
    a damper's torque c theta' jumps at engagement, the curvature cannot; the spring latch's had
    the opposite sign, a difference of twice the peak)."""
    diffs = []
    for n in (4, 8, 16):
        pl = deploy(Case(k=0.1, zeta=0.02), n_el=n, dtau=1e-3, post_lock_periods=1.5, latch=latch).post_lock
        assert pl.M_R_peak > 0.1
        diffs.append(pl.info["M_R_max_difference"] / pl.M_R_peak)
    # EI kappa at the element end converges as the mesh is refined, the reaction with it
    assert diffs[2] < diffs[1] < diffs[0]
    assert diffs[2] < last


def test_agrees_with_memo_reduced_model_at_small_k():
    w1, b, tau_lin = memo_linear(0.1, 1.0)
    assert abs(tau_lin - math.pi / 2) < 0.01          # memo: close to the rigid pi/2
    smooth = math.pi / (2 * w1)                       # passage of the coupled pendulum mode alone
    d = deploy(Case(k=0.1), n_el=8, dtau=1e-3)
    # zeta = 0: the flexural ripple (amplitude (1-b) pi/2 in theta, rate ~pi/2) moves the first
    # passage by up to (1-b); the FE boom has more than the memo's one shape, hence 1.5 (1-b)
    assert abs(d.tau_D - smooth) < 1.5 * (1 - b)
    assert abs(d.w_lock) < 0.05
    damped = deploy(Case(k=0.1, zeta=0.02), n_el=8, dtau=1e-3)
    assert damped.tau_D == pytest.approx((math.pi / 2 + math.asin(0.02)) / w1, abs=0.01)
    assert abs(damped.w_lock) < 0.02


def test_results_do_not_move_with_axial_stiffness():
    r = [deploy(Case(k=1.0, zeta=0.02), n_el=8, dtau=1e-3, axial_factor=a) for a in (1e4, 1e5, 1e6)]
    for a, b in zip(r, r[1:]):
        assert abs(b.tau_D - a.tau_D) < 1e-3 and abs(b.w_lock - a.w_lock) < 1e-3


def test_compliant_damped_latch():
    d = deploy(Case(k=0.1), n_el=4, dtau=1e-3, post_lock_periods=2.0,
               latch=Latch(stiffness=50.0, damping=0.5))
    assert d.locked and d.info["latch_energy_lost"] == 0.0
    assert np.all(np.isfinite(d.post_lock.M_R)) and d.post_lock.M_R_peak > 0


def _first_steps(model, ss, n_steps):
    """Run n_steps fixed steps (no fallback halving) from rest; True if Exudyn succeeded."""
    ss.timeIntegration.adaptiveStep = False
    ss.timeIntegration.endTime = n_steps * 2e-3
    ss.timeIntegration.numberOfSteps = n_steps
    model.set_deployed(locked=False)
    try:
        solver.solve(model, ss)
    except RunFailure as err:
        assert err.failure is Failure.SOLVER
        return False
    return True


def test_fine_mesh_newton_needs_the_round_off_scaled_tolerance():
    # k = 0.01: the driving torque is k pi/2 = 0.016, the residual's round-off floor from the
    # axial terms (EA/h = 6.4e6 at n_el = 64) is ~1e-8: Exudyn's absolute tolerance 1e-10 and
    # 1e-8 of the torque are both below it, so Newton stagnates and fails at the first step
    model = build_model(spec(Case(k=0.01, zeta=0.02), n_el=64))
    ss = run.settings(2e-3, 0.0, 1.0, 0.8, scenario=model.scenario, from_rest=True)
    assert 1e-10 < run.residual_floor(model.scenario) < 1e-6
    assert _first_steps(model, ss, 3)
    ss = run.settings(2e-3, 0.0, 1.0, 0.8, scenario=model.scenario, from_rest=True)
    ss.timeIntegration.newton.absoluteTolerance = 1e-10      # Exudyn's defaults
    ss.timeIntegration.newton.relativeTolerance = 1e-8
    assert not _first_steps(model, ss, 3)


def test_fine_mesh_start_needs_zero_initial_accelerations():
    # the sudden preload torque on the root slope of a fine mesh: consistent initial
    # accelerations put h^2 a_0 into generalized-alpha's first guess and Newton diverges
    model = build_model(spec(Case(k=10, zeta=0.02), n_el=64))
    ss = run.settings(2.5e-4, 0.0, 1.0, 0.8, scenario=model.scenario, from_rest=True)
    assert _first_steps(model, ss, 3)
    ss = run.settings(2.5e-4, 0.0, 1.0, 0.8, scenario=model.scenario, from_rest=True)
    ss.timeIntegration.generalizedAlpha.computeInitialAccelerations = True
    assert not _first_steps(model, ss, 3)


@pytest.mark.parametrize("k, zeta", [(0.01, 0.02), (10.0, 0.0)])
def test_fine_mesh_deploys_with_fixed_steps(k, zeta):
    d = deploy(Case(k=k, zeta=zeta), n_el=32, dtau=1e-3)
    assert d.locked and d.info["reduced_steps"] == 0
    assert d.info["wall_time_s"] < 10
    coarse = deploy(Case(k=k, zeta=zeta), n_el=8, dtau=1e-3)
    if zeta > 0:   # damped: the lock-up state is mesh-converged
        assert abs(d.tau_D - coarse.tau_D) < 1e-3 and abs(d.w_lock - coarse.w_lock) < 1e-3


def test_wall_clock_guard_gives_failed_not_a_hang():
    d = deploy(Case(k=0.1), n_el=16, dtau=1e-4, wall_limit=0.05)
    assert d.status is Status.FAILED and "wall-clock" in d.reason
    assert d.histories.tau[-1] < 1.0


def test_no_lockup_within_tau_max():
    d = deploy(Case(k=0.1), n_el=2, dtau=5e-3, tau_max=0.5)
    assert d.status is Status.NO_LOCKUP and "tau_max" in d.reason
    assert math.isnan(d.tau_D)
    assert d.histories.tau[-1] == pytest.approx(0.5)


@pytest.mark.parametrize("kw, name", [
    (dict(n_el=0), "n_el"), (dict(n_el=2.5), "n_el"), (dict(dtau=0.0), "dtau"),
    (dict(dtau=-1e-3), "dtau"), (dict(tau_max=0.0), "tau_max"),
    (dict(post_lock_periods=-1.0), "post_lock_periods"), (dict(full="yes"), "full"),
    (dict(axial_factor=0.0), "axial_factor"), (dict(spectral_radius=2.0), "spectral_radius"),
    (dict(wall_limit=0.0), "wall_limit"), (dict(bogus=1), "bogus"), (dict(latch="hard"), "latch"),
    (dict(spring_law=3), "spring_law"),
])
def test_invalid_options_name_the_parameter(kw, name):
    with pytest.raises(ParameterError, match=name):
        deploy(Case(k=0.1), **kw)


def test_case_must_be_a_case():
    with pytest.raises(ParameterError, match="case"):
        deploy({"k": 0.1})


@pytest.mark.parametrize("k", [0.1, 10.0])
def test_newton_tolerance_is_converged(k, monkeypatch):
    """The Newton tolerance chosen for speed does not move the lock-up state: against a 100x tighter
    one, tau_D and w_lock agree to 1e-6 (the discretisation error is ~1e-4, docs/models.md)."""
    case = Case(k, zeta=0.02)
    a = deploy(case, n_el=8, dtau=1e-3)
    monkeypatch.setattr(solver, "_NEWTON_RTOL", solver._NEWTON_RTOL / 100)
    b = deploy(case, n_el=8, dtau=1e-3)
    assert abs(a.tau_D - b.tau_D) < 1e-6 and abs(a.w_lock - b.w_lock) < 1e-6


@pytest.mark.parametrize("m_R", [math.inf, 1.0])
@pytest.mark.slow
def test_locked_frequency_is_the_beam_modes_on_fine_meshes_too(m_R):
    """The unit of the post-lock window: the first flexible frequency of the locked boom, equal to
    eq 14's first mode (reduced/postlock.py), on every mesh.  The free hub's rigid translation
    has a round-off frequency that passed a threshold at n_el = 64 (0.004 against 8.13): it is
    left out by count."""
    from boomdeploy.reduced import postlock

    case = Case(k=0.1, m_R=m_R)
    exact = postlock.modes(case, 3).omega_1
    for n in (16, 64, 128):
        assert run.locked_frequency(spec(case, n_el=n)) == pytest.approx(exact, rel=1e-5), n
