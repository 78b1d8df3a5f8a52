"""The MuJoCo engine (compare/engines/mujoco.py over its chain, mujoco_chain.py) at small N: its
geometry, its agreement with the Exudyn model and its second-order convergence in N, the latch,
and MuJoCo's silent resets."""
import math

import numpy as np
import pytest

pytest.importorskip("mujoco")

from boomdeploy import Case, Failure, Status  # noqa: E402
from boomdeploy.compare import get_engine  # noqa: E402
from boomdeploy.compare.engines.mujoco import MujocoEngine  # noqa: E402
from boomdeploy.compare.engines.mujoco_chain import (Chain, States, captured_warnings, deploy_phase,  # noqa: E402
                                                    latch, outputs)
from boomdeploy.compare.schema import violations  # noqa: E402
from boomdeploy.result import RunFailure  # noqa: E402

FREE = Case(1.0, m_R=2.0, zeta=0.05)
FIXED = Case(0.3, zeta=0.02)


def test_tip_deflection_formula_is_mujocos_geometry():
    ch = Chain.build(FREE, 6, 1e-4)
    rng = np.random.default_rng(1)
    ch.data.qpos[:] = rng.normal(0, 0.3, ch.model.nq)
    theta, v, w = outputs(ch, ch.data.qpos.copy())
    root, tip = ch.sites()
    e2 = np.array([-math.cos(theta[0]), math.sin(theta[0])])
    assert w[0] == pytest.approx(float((tip - root) @ e2), abs=1e-12)
    assert root[1] == pytest.approx(v[0], abs=1e-12)          # the hub carries the root along y
    assert np.linalg.norm(tip - root) <= 1.0                    # inextensible: the chord is at most L


@pytest.fixture(scope="module")
def exudyn_fine():
    return {c: get_engine("exudyn:n_el=32:dtau=5e-4:estimate=false", post_lock_periods=1)(c) for c in (FREE, FIXED)}


@pytest.mark.parametrize("case", [FREE, FIXED], ids=["free hub", "fixed hub"])
@pytest.mark.slow
def test_converges_at_second_order_to_the_exudyn_model(case, exudyn_fine):
    ref = exudyn_fine[case]
    runs = {n: MujocoEngine(n=n, post_lock_periods=1)(case) for n in (5, 10, 20)}
    for r in runs.values():
        assert r.status is Status.LOCKED and violations(r, case) == ()
    tau = {n: r.tau_D for n, r in runs.items()}
    ratio = (tau[5] - tau[10]) / (tau[10] - tau[20])
    assert 3.0 < ratio < 5.0                                   # self-convergence ~1/N^2 (ratio 4)
    richardson = tau[20] + (tau[20] - tau[10]) / 3
    assert abs(richardson - ref.tau_D) < 3e-4                   # Exudyn at n_el = 32 is good to ~1e-4
    assert abs(runs[20].w_lock - ref.w_lock) < 1e-3 and abs(runs[20].v_lock - ref.v_lock) < 1e-3
    # the root moment after lock-up: same sign and size as the Exudyn model's
    assert runs[20].post_lock.M_R_peak == pytest.approx(ref.post_lock.M_R_peak, rel=0.02)
    j = len(ref.post_lock.tau) // 8
    i = np.searchsorted(runs[20].post_lock.tau, ref.post_lock.tau[j])
    assert np.sign(runs[20].post_lock.M_R[i]) == np.sign(ref.post_lock.M_R[j])


def test_latch_stops_the_root_and_keeps_the_hub_momentum():
    engine = MujocoEngine(n=6)
    ch = Chain.build(FREE, 6, engine.step(FREE))
    _, lock = deploy_phase(ch, 10.0, 2e-3, math.inf)
    S = States(ch)
    v_plus, lost = latch(ch, S, lock)
    M = ch.mass_matrix()
    i_v, i_th = ch.dof_index("v"), ch.dof_index("theta")
    assert abs(v_plus[i_th]) < 1e-12 and lost > 0
    assert (M @ v_plus)[i_v] == pytest.approx((M @ lock[S.qvel])[i_v], rel=1e-12)   # y momentum kept


def test_mujocos_silent_reset_is_a_failure():
    ch = Chain.build(FIXED, 6, 1e-4)
    ch.data.qvel[0] = np.nan                       # MuJoCo warns and resets the state instead of failing
    with captured_warnings() as said, pytest.raises(RunFailure) as err:
        deploy_phase(ch, 1.0, 2e-3, math.inf)
    assert "QVEL" in said[0]                       # its text, kept out of MUJOCO_LOG.TXT
    assert err.value.failure is Failure.SOLVER and "mjWARN" in err.value.reason


def test_an_unstable_step_breaks_energy_conservation_and_fails():
    """Springs keep energy, the damper only takes it: MuJoCo's energy may only fall.  At N = 40,
    dt omega_max = 0.5 is inside RK4's linear limit but the moving chain goes unstable."""
    r = MujocoEngine(n=40, dt=3.9e-5, tau_max=0.2)(FREE)
    assert r.status is Status.FAILED and r.failure is Failure.BLOW_UP and "energy grew" in r.reason


def test_a_step_beyond_rk4_stability_is_refused_and_no_lock_up_is_reported():
    r = MujocoEngine(n=8, dt=0.01)(FIXED)
    assert r.status is Status.FAILED and "dt = 0.01" in r.reason and "stability" in r.reason
    r = MujocoEngine(n=6, tau_max=0.5)(FIXED)
    assert r.status is Status.NO_LOCKUP and r.histories.tau[-1] == pytest.approx(0.5, abs=1e-3)


def test_engine_words_and_options():
    e = get_engine("mujoco:n=8:dt=5e-5", post_lock_periods=2)
    assert (e.n, e.dt, e.post_lock_periods) == (8, 5e-5, 2) and "mujoco" in e.version
    assert e.refined().n == 16 and e.refined().dt == pytest.approx(1.25e-5)
    from boomdeploy import ParameterError

    for word, name in (("mujoco:segments=3", "segments"), ("mujoco:n=1", "n "), ("mujoco:dt=-1", "dt")):
        with pytest.raises(ParameterError, match=name):
            get_engine(word)


FOLDING = Case(10.0, zeta=0.02)      # the reference table's fixed-mT1-k10-z0.02: w_lock ~ 0.64, the boom folds


@pytest.mark.slow
def test_at_large_k_the_chain_converges_at_second_order_once_the_root_layer_is_resolved():
    """At k = 10 the root spring's moment k pi/2 bends a layer at the root: from N = 20 on the tip
    deflection converges at order ~2 (N = 20, 40, 60, unevenly spaced: p solves d1/d2), and the
    default N (60 at k > 3) is within the reference's bars plus the certification's allowance."""
    from boomdeploy.compare.certify import TOLERANCES
    from boomdeploy.compare.engines.mujoco import default_hinges
    from boomdeploy.compare.reference import load
    from scipy.optimize import brentq

    ns = (20, 40, 60)
    runs = {n: MujocoEngine(n=n)(FOLDING) for n in ns}
    w = [runs[n].w_lock for n in ns]
    ratio = (w[1] - w[0]) / (w[2] - w[1])
    p = brentq(lambda p: (40.0**-p - 20.0**-p) / (60.0**-p - 40.0**-p) - ratio, 0.2, 6.0)
    assert 1.6 < p < 3.0
    ref = next(r for r in load() if r.case == FOLDING)
    assert default_hinges(FOLDING.k) == 60
    for q in ("tau_D", "w_lock"):
        allowed = TOLERANCES[q].allowed(getattr(ref, q), getattr(ref.errors, q))
        assert abs(getattr(runs[60], q) - getattr(ref, q)) <= allowed
    assert abs(runs[20].w_lock - ref.w_lock) > TOLERANCES["w_lock"].abs   # N = 20 is not enough there
