"""Physics checks of the Exudyn boom model (coarse meshes, short runs)."""
import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.linalg import null_space
from scipy.optimize import brentq

from boomdeploy import Case, ParameterError, Status
from boomdeploy import scenario as S
from boomdeploy.result import Failure, RunFailure
from boomdeploy.models import Latch, build_model, deploy, memo_scenario, spec
from boomdeploy.models import assembly as A
from boomdeploy.models import geometry as G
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


@pytest.mark.parametrize("latch, last", [(S.RigidLatch(), 5e-3), (S.SpringLatch(50.0, 0.0), 1e-2)])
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
               latch=S.SpringLatch(stiffness=50.0, damping=0.5))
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


# --- the parts of models/: end reasons, dispatch, geometry, the latch projection -----------------

def test_every_end_reason_has_its_message_and_a_run_ends_with_one():
    from boomdeploy.models.stages import EndReason
    assert len({r.value for r in EndReason}) == len(EndReason)
    for r in EndReason:
        assert isinstance(r.value, str) and isinstance(r.message, str) and len(r.message) > 10, r
    model = build_model(spec(Case(k=1.0), n_el=2))
    r = run.run_stages(model, dt=1e-2)
    assert r.ended is EndReason.EVENT and r.ended == "event" and len(r.lockups) == 1   # the old word still equals it
    r = run.run_stages(model, dt=1e-2, end=S.End(time=0.2))
    assert r.ended is EndReason.END_TIME and not r.lockups
    r = run.run_stages(model, dt=1e-2, end=S.End(time=0.2, event="all-locked"))
    assert r.ended is EndReason.NO_LOCKUP
    r = run.run_stages(model, dt=1e-2, on_step=lambda mbs, t: t < 0.1)
    assert r.ended is EndReason.STOPPED


def test_a_failure_carries_the_partial_run(monkeypatch):
    """A breakdown in the stage after a lock-up (the wall clock, here forced in the first step
    after the latch) raises StagedRunFailure, a RunFailure whose ``partial`` holds the first stage,
    its lock-up and the cut second stage; the scenario's result keeps that lock-up."""
    from boomdeploy.models.outputs import simulate_scenario
    from boomdeploy.models.stages import EndReason, Run, StagedRunFailure
    call = solver.StepWatch.__call__

    def late(self, mbs, t):
        if self.restart and self.t_last is not None:
            self.timeout = True
            return False
        return call(self, mbs, t)

    monkeypatch.setattr(solver.StepWatch, "__call__", late)
    sc = replace(memo_scenario(Case(k=1.0), n_el=2), end=S.End(time=10.0, event="all-locked", after=1.0),
                 solver=S.Solver(dt=1e-2))
    model = A.assemble(sc)
    with pytest.raises(StagedRunFailure) as info:
        run.run_stages(model)
    err = info.value
    assert isinstance(err, RunFailure) and err.failure is Failure.WALL_CLOCK
    assert isinstance(err.partial, Run) and err.partial.ended is EndReason.FAILED
    assert len(err.partial.lockups) == 1 and len(err.partial.stages) == 2
    first, cut = err.partial.stages
    assert first.t1 == err.partial.lockups[0].time == cut.t0 and cut.t1 > cut.t0
    assert first.locked == frozenset() and cut.locked == {0}
    r = simulate_scenario(sc)
    assert r.status is Status.FAILED and r.failure is Failure.WALL_CLOCK and len(r.lockups) == 1


def test_every_hub_and_latch_kind_has_its_behaviour():
    from boomdeploy.models import hubs, latches
    assert set(S.HUBS.values()) <= set(hubs.HUB_KINDS)
    assert set(S.LATCHES.values()) <= set(latches.LATCH_KINDS)
    for cls in S.HUBS.values():
        assert hubs.of(cls.__new__(cls)) is hubs.HUB_KINDS[cls]
    with pytest.raises(ParameterError, match="register"):
        hubs.of(object())
    with pytest.raises(ParameterError, match="register"):
        latches.of(object())
    assert latches.of(S.RigidLatch()).jumps and not latches.of(S.SpringLatch(1.0)).jumps
    assert latches.of(S.NoLatch()).keeps_drive


def test_a_new_hub_kind_is_its_definition_and_one_registry_entry(monkeypatch):
    """A toy hub kind, a rail along y, defined here and given its Exudyn behaviour through
    models.hubs alone: the memo's half model on it is the one on GuidedHub, to the bit."""
    from dataclasses import dataclass
    from boomdeploy.models import hubs

    @dataclass(frozen=True)
    class Rail:
        mass: float
        kind = "rail"

        def check(self, where="hub"):
            pass

    def on_rail(hub, coords):
        coords.fix(0)        # x
        coords.fix(2)        # the angle
        return ()

    monkeypatch.setitem(S.HUBS, "rail", Rail)
    monkeypatch.setitem(hubs.HUB_KINDS, Rail, hubs.HubKind(
        body=lambda hub, sc: (hub.mass, 0.5 * hub.mass * (0.1 * max(b.length for b in sc.booms)) ** 2),
        constrain=on_rail, turns=False, rigid_modes=lambda hub, ux, uy, ur: [uy]))
    guided = replace(memo_scenario(Case(k=1.0, m_R=1.0), n_el=2), solver=S.Solver(dt=1e-2))
    rail = replace(guided, hub=Rail(mass=guided.hub.mass))
    a, b = (run.run_stages(A.assemble(sc)) for sc in (guided, rail))
    assert a.lockups == b.lockups and a.lockups[0].time > 0.5
    np.testing.assert_array_equal(a.stages[0].hub.pose, b.stages[0].hub.pose)
    assert abs(b.stages[0].hub.pose[-1, 2]) > 1e-3          # the rail's hub moved along y


def test_the_builder_latch_is_the_scenario_latch():
    assert Latch() == S.RigidLatch() and Latch(50.0, 0.5) == S.SpringLatch(50.0, 0.5)
    assert spec(Case(k=1.0)).latch == S.RigidLatch()
    with pytest.raises(ParameterError, match="latch"):
        spec(Case(k=1.0), latch=S.NoLatch())


@pytest.mark.parametrize("sense", [1, -1])
def test_a_straight_boom_has_its_root_angle_and_no_tip_deflection(sense):
    direction, L = (0.6, 0.8), 2.0
    thetas = np.linspace(-3.0, 3.0, 13)
    for hub_angle in (0.0, 0.7):
        d = G.turned(direction, hub_angle)
        for theta in thetas:         # one state (math)
            e1 = G.turned(d, theta, sense)
            root = (0.3, -0.2)
            tip = (root[0] + L * e1[0], root[1] + L * e1[1])
            assert G.root_angle(e1, d, sense) == pytest.approx(theta, abs=1e-14)
            assert G.tip_deflection(root, tip, G.root_tangent(d, theta, sense), sense) == pytest.approx(0.0, abs=1e-14)
        # a history (numpy)
        D = G.turned(direction, np.full_like(thetas, hub_angle))
        E1 = G.turned(D, thetas, sense)
        np.testing.assert_allclose(G.root_angle(E1, D, sense), thetas, atol=1e-14)
        roots = np.zeros((2, len(thetas)))
        tips = roots + L * np.array(E1)
        np.testing.assert_allclose(G.tip_deflection(roots, tips, G.root_tangent(D, thetas, sense), sense), 0.0,
                                   atol=1e-14)


def test_root_rate_is_the_slope_rate_relative_to_the_hub():
    phi, phi_dot, hub_rate = 0.4, 1.5, 0.25
    slope = (2.0 * math.cos(phi), 2.0 * math.sin(phi))           # |r'| = 2: the rate divides it out
    slope_t = (-2.0 * math.sin(phi) * phi_dot, 2.0 * math.cos(phi) * phi_dot)
    assert G.root_rate(slope, slope_t, hub_rate, 1) == pytest.approx(phi_dot - hub_rate, rel=1e-15)
    assert G.root_rate(slope, slope_t, hub_rate, -1) == pytest.approx(hub_rate - phi_dot, rel=1e-15)


@pytest.mark.parametrize("sense", [1, -1])
def test_a_circular_arc_has_its_curvature_and_tip_deflection(sense):
    """A boom bent to a circular arc of radius R from a root tangent e1, turning towards e2 =
    rot90(e1): its tip is at R sin(L/R) e1 + R (1 - cos(L/R)) e2, so w = -sense R (1 - cos(L/R)),
    and the curvature r' x r'' / |r'|^2 is 1/R (the cubic Hermite element's to O(h^2))."""
    R, L, theta = 1.5, 1.0, 0.3
    d = (0.0, 1.0)
    e1 = G.turned(d, theta, sense)
    e2 = G.rot90(e1)

    def point(s):                    # position and unit tangent at arc length s
        a = s / R
        return (R * math.sin(a) * e1[0] + R * (1 - math.cos(a)) * e2[0],
                R * math.sin(a) * e1[1] + R * (1 - math.cos(a)) * e2[1],
                math.cos(a) * e1[0] + math.sin(a) * e2[0], math.cos(a) * e1[1] + math.sin(a) * e2[1])

    tip = point(L)
    assert G.root_angle(point(0.0)[2:], d, sense) == pytest.approx(theta, abs=1e-15)
    assert G.tip_deflection((0.0, 0.0), tip[:2], e1, sense) == pytest.approx(-sense * R * (1 - math.cos(L / R)),
                                                                            rel=1e-14)
    for h in (0.1, 0.01):
        kappa = G.root_curvature(point(0.0), point(h), h)[0]
        assert kappa == pytest.approx(1 / R, rel=0.02 * (h / 0.1) ** 2)
    # a cubic centre line is the element's own: kappa(0) = 2a exactly for y = a x^2 + b x^3
    a, b, h = 0.7, -0.4, 0.3
    kappa = G.root_curvature([0.0, 0.0, 1.0, 0.0], [h, a * h**2 + b * h**3, 1.0, 2 * a * h + 3 * b * h**2], h)
    assert kappa[0] == pytest.approx(2 * a, rel=1e-13)


def test_the_plastic_impact_is_the_closed_form_of_two_masses():
    """Two masses locked together (G = [1, -1]): they move on at the common velocity, momentum
    kept, the energy m1 m2 / (m1 + m2) (v1 - v2)^2 / 2 lost; dense and sparse alike."""
    from scipy.sparse import csc_matrix
    from scipy.sparse.linalg import splu
    from boomdeploy.impact import plastic_impact
    m1, m2, v1, v2 = 2.0, 3.0, 1.5, -0.5
    M, G_, v = np.diag([m1, m2]), np.array([[1.0, -1.0]]), np.array([v1, v2])
    v_plus, lost = plastic_impact(M, G_, v)
    np.testing.assert_allclose(v_plus, (m1 * v1 + m2 * v2) / (m1 + m2), rtol=1e-15)
    assert lost == pytest.approx(0.5 * m1 * m2 / (m1 + m2) * (v1 - v2) ** 2, rel=1e-14)
    Ms = csc_matrix(M)
    v_sparse, lost_sparse = plastic_impact(Ms, G_, v, solve=splu(Ms).solve)
    np.testing.assert_allclose(v_sparse, v_plus, rtol=1e-15)
    assert lost_sparse == pytest.approx(lost, rel=1e-15)


def test_the_geometry_and_the_impact_load_no_exudyn():
    """Another engine (the MuJoCo chain, the reduced levels) calls them without Exudyn."""
    import subprocess
    import sys
    code = ("import sys, boomdeploy.models.geometry, boomdeploy.impact; "
            "assert 'exudyn' not in sys.modules and 'scipy' not in sys.modules, sorted(sys.modules)")
    subprocess.run([sys.executable, "-c", code], check=True)
