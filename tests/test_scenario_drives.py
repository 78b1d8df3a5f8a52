"""Root drives beyond the memo's spring: a one-sided stop, laws that read the boom's state, the
damping rule of a law, drives in parallel; the user's post-step hook; SI scenarios through SIBoom.
Coarse meshes, short runs."""
import dataclasses
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from boomdeploy import Case, ParameterError, SIBoom
from boomdeploy import scenario as S
from boomdeploy.units import UNITS
from boomdeploy.models import assembly as A
from boomdeploy.models import deploy, memo_scenario, run, si_scenario, solver
from boomdeploy.models.outputs import simulate_scenario


def into_stop(damping, *, EI=1e3, end=4.6, dt=1e-3, rho=1.0, T=1.0, angle=1.0, stiffness=200.0):
    """A stiff boom (rigid inertia about the root J = (m_T + m_B/3) L^2 = 2) driven from rest by a
    constant torque T into a stop at ``angle``; no latch (lock angle pi is never reached)."""
    stop = S.StopDrive(angle=angle, stiffness=stiffness, damping=damping)
    b = S.Boom(length=1.0, EI=EI, mass_per_length=3.0, tip_mass=1.0, EA=1e6, n_el=4,
               drive=(S.TorqueDrive(T), stop), lock_angle=math.pi, latch=S.NoLatch())
    return S.Scenario(hub=S.FixedHub(), booms=(b,), end=S.End(end), solver=S.Solver(dt=dt, spectral_radius=rho))


# --- the one-sided stop ------------------------------------------------------------------------

def test_stop_law_is_one_sided_smooth_and_its_potential_is_its_torque():
    stop = S.StopDrive(angle=1.0, stiffness=200.0, damping=5.0, width=1e-3)
    S.Scenario(hub=S.FixedHub(), booms=(S.Boom(1.0, 1.0, 1.0, drive=stop),), end=S.End(1.0))
    assert stop.torque_at(0.999, 10.0) == 0.0                            # no torque before it
    assert stop.torque_at(1.2, -100.0) == 0.0                            # leaving fast: it never pulls
    assert stop.torque_at(1.2, 0.0) == pytest.approx(-200.0 * (0.2 - 5e-4))
    th = np.linspace(0.99, 1.01, 2001)
    T = np.array([stop.torque_at(x, 0.0) for x in th])
    stiffness = -np.diff(T) / np.diff(th)                               # continuous: 0 -> 200 over the width
    assert np.max(np.abs(np.diff(stiffness))) < 200.0 * 0.02
    U = stop.potential(th, None)
    np.testing.assert_allclose(-np.diff(U) / np.diff(th), 0.5 * (T[1:] + T[:-1]), atol=1e-5)   # trapezoid error ~ k h^2 / width
    below = S.StopDrive(angle=-0.5, stiffness=10.0, side=-1)
    S.Scenario(hub=S.FixedHub(), booms=(S.Boom(1.0, 1.0, 1.0, drive=below),), end=S.End(1.0))
    assert below.torque_at(-0.4, 0.0) == 0.0 and below.torque_at(-0.6, 0.0) > 0.0


def test_torque_into_an_undamped_stop_keeps_energy_and_bounces_back():
    """No damper, rho_inf = 1: kinetic + strain + the stop's potential - T theta stays constant
    (1e-4 of T theta_stop); the boom reaches the stop at the rigid time sqrt(2 J theta_s / T) = 2,
    sinks in as far as the rigid balance stiffness S(p) = T (theta_s + p) says (the stiff boom
    keeps a little energy in bending: within 5 %) and bounces back to where it started."""
    sc = into_stop(0.0)
    r = simulate_scenario(sc)
    s, T, stop = r.series, 1.0, sc.booms[0].drive[1]
    th = s["theta[0]"]
    E = s["kinetic_energy"] + s["strain_energy"] + s["spring_energy"] - T * th
    assert np.max(np.abs(E[2:] - E[2])) < 1e-4 * T * stop.angle
    assert r.t[np.argmax(th >= stop.angle)] == pytest.approx(2.0, abs=1e-2)
    p_rigid = brentq(lambda p: float(stop.potential(stop.angle + p, None)) - T * (stop.angle + p), 1e-6, 1.0)
    assert np.max(th) - stop.angle == pytest.approx(p_rigid, rel=0.05)
    assert np.min(th[np.argmax(th):]) < 0.01 * stop.angle


def test_torque_into_a_damped_stop_rests_where_stop_and_torque_balance():
    """With a damper the boom comes to rest in the stop at p = T / stiffness + width / 2, where
    the contact's spring holds the drive's torque (the boom itself unloaded)."""
    sc = into_stop(20.0, EI=1e4, end=8.0, dt=2e-3, rho=0.8)
    r = simulate_scenario(sc)
    stop = sc.booms[0].drive[1]
    assert r.series["theta[0]"][-1] == pytest.approx(stop.angle + 1.0 / stop.stiffness + stop.width / 2, abs=1e-6)
    assert abs(r.series["theta_dot[0]"][-1]) < 1e-5
    assert np.max(r.series["theta[0]"]) < stop.angle + 0.08                 # it overshot less than undamped


def test_a_lock_angle_near_pi_locks_on_time_and_pi_never_locks():
    """A stiff boom (J = 2 about its root) under a constant torque T = 1: theta = T t^2 / (2 J), so a
    rigid latch at 3.0 engages at t = sqrt(12), one just below pi at sqrt(4 lock) though its step
    also crosses pi, where atan2 wraps (theta is followed continuously: run.RootAngles).  At pi no lock-up is looked for: the boom swings on past it
    and the run, with every boom done, is not a no-lockup."""
    def run(lock, end):
        b = S.Boom(length=1.0, EI=1e3, mass_per_length=3.0, tip_mass=1.0, EA=1e6, n_el=4,
                   drive=S.TorqueDrive(1.0), lock_angle=lock, latch=S.RigidLatch())
        return simulate_scenario(S.Scenario(hub=S.FixedHub(), booms=(b,), end=S.End(end), solver=S.Solver(dt=1e-3)))

    near = run(3.0, 3.6)
    assert near.lockups[0].time == pytest.approx(math.sqrt(12.0), rel=1e-3)
    for lock in (3.1405, 3.1414):     # within a step of pi: the step crosses the lock and theta's wrap
        x = run(lock, 3.7).lockups[0]
        assert x.time == pytest.approx(math.sqrt(4 * lock), rel=1e-3)
    free = run(math.pi, 4.0)
    assert not free.lockups and free.status.value == "locked" and "without a lock" in free.reason
    assert np.max(free.series["theta[0]"]) > math.pi + 0.1              # past pi, theta continuous


def test_stop_and_parallel_drives_from_toml():
    text = """
[hub]
kind = "fixed"
[end]
time = 1.0
[[boom]]
length = 1.0
EI = 1.0
mass_per_length = 3.0
latch = { kind = "none" }
[[boom.drive]]
kind = "torque"
torque = 1.0
[[boom.drive]]
kind = "stop"
angle = 1.2
stiffness = 100.0
damping = 2.0
"""
    sc = S.loads(text)
    assert [type(d) for d in sc.booms[0].drives] == [S.TorqueDrive, S.StopDrive]
    assert sc.booms[0].drive[1].width == 1e-3 and sc.booms[0].drive[1].side == 1
    assert S.loads(S.dumps(sc)) == sc
    with pytest.raises(ParameterError, match=r"boom\[0\]\.drive\[1\]\.stiffness"):
        S.loads(text.replace("stiffness = 100.0", "stiffness = -1.0"))
    with pytest.raises(ParameterError, match=r"boom\[0\]\.drive must be a drive or a non-empty tuple"):
        S.Boom(1.0, 1.0, 1.0, drive=()).check("boom[0]")


# --- laws that read the boom's state -----------------------------------------------------------

def law_boom(law, **kw):
    base = dict(length=1.0, EI=1.0, mass_per_length=3.0, tip_mass=1.0, EA=1e5, n_el=4, drive=S.LawDrive(law),
                latch=S.NoLatch(), lock_angle=math.pi)
    base.update(kw)
    return S.Boom(**base)


def test_a_law_receives_the_boom_state_of_the_outputs():
    """A law that reads the BoomState (a Python function of four arguments) sees, at the end of
    each step, the w and M_root the outputs report for that step (w_dot: next test)."""
    seen = {}

    def law(theta, theta_dot, t, state):
        seen[round(t, 9)] = state          # the last call of a step is at its converged state
        return 1.0 * (math.pi / 2 - theta)

    sc = S.Scenario(hub=S.FreeHub(mass=2.0, inertia=0.3), booms=(law_boom(law, direction=(1.0, 1.0)),),
                    end=S.End(1.5), solver=S.Solver(dt=2e-3))
    r = simulate_scenario(sc)
    rows = [k for k, t in enumerate(r.t) if round(t, 9) in seen and k > 0]
    assert len(rows) > 700
    w = np.array([seen[round(r.t[k], 9)].w for k in rows])
    M = np.array([seen[round(r.t[k], 9)].M_root for k in rows])
    assert np.max(np.abs(r.series["w[0]"])) > 0.05
    np.testing.assert_allclose(w, r.series["w[0]"][rows], atol=1e-6 * np.max(np.abs(w)))
    np.testing.assert_allclose(M, r.series["M_root[0]"][rows], atol=1e-6 * np.max(np.abs(M)))


def test_a_law_of_the_tip_rate_does_its_work_and_calms_the_boom():
    """The expression law T = (pi/2 - theta) - g w_dot (tip-rate feedback, no other damper, rho_inf
    = 1, fixed hub): the energy changes by exactly the feedback's work, -g int theta_dot dw, summed
    from the w and theta_dot histories (5e-6 of the energy, while the work is ~40 % of it: so the
    w_dot the law gets is the rate of the outputs' w); and the closed loop does what such feedback
    is for: it bends the boom far less than the open-loop spring (peak strain energy under 1/3)."""
    peak = {}
    for g in (0.0, 2.0):
        sc = S.Scenario(hub=S.FixedHub(), booms=(law_boom(f"(pi/2 - theta) - {g}*w_dot"),), end=S.End(4.0),
                        solver=S.Solver(dt=1e-3, spectral_radius=1.0))
        assert sc.booms[0].drive.uses_state
        s = simulate_scenario(sc).series
        peak[g] = np.max(s["strain_energy"])
        if g == 0.0:
            continue
        E = s["kinetic_energy"] + s["strain_energy"] + 0.5 * (math.pi / 2 - s["theta[0]"]) ** 2
        work = np.concatenate([[0.0], np.cumsum(-g * 0.5 * (s["theta_dot[0]"][1:] + s["theta_dot[0]"][:-1])
                                                * np.diff(s["w[0]"]))])
        gap = E - work
        assert np.max(np.abs(gap[2:] - gap[2])) < 5e-6 * np.max(E)
        assert abs(work[-1]) > 0.3 * np.max(E)
    assert peak[2.0] < peak[0.0] / 3


def test_state_names_in_expressions():
    assert S.Expression("theta + M_root", S.LAW_VARIABLES, "x").uses("M_root")
    assert not S.Expression("theta", S.LAW_VARIABLES, "x").uses("w")
    b = law_boom("1 - theta")
    S.Scenario(hub=S.FixedHub(), booms=(b,), end=S.End(1.0))
    assert not b.drive.uses_state                       # the assembly computes no BoomState for it
    b = law_boom(lambda th, thd, t: 1.0)
    S.Scenario(hub=S.FixedHub(), booms=(b,), end=S.End(1.0))
    assert b.drive.law.variables == ("theta", "theta_dot", "t") and not b.drive.uses_state
    with pytest.raises(ParameterError, match=r"boom\[0\]\.drive\.law.*'v'"):
        S.Scenario(hub=S.FixedHub(), booms=(law_boom("theta + v"),), end=S.End(1.0))


# --- the damping rule ------------------------------------------------------------------------

def test_law_damping_is_the_spring_drives_damper(monkeypatch):
    """LawDrive(law, damping=c) is T = law - c theta_dot: the same run as SpringDrive(k, c) (two code
    paths, C++ and Python, compared with Newton converged far below 1e-9)."""
    monkeypatch.setattr(solver, "_NEWTON_RTOL", 1e-10)
    end = S.End(4.0, event="all-locked")
    a = S.Scenario(hub=S.GuidedHub(mass=1.5), end=end, booms=(law_boom(None, drive=S.SpringDrive(1.0, 0.3),
                                                                       lock_angle=math.pi / 2, latch=S.RigidLatch()),))
    b = S.Scenario(hub=S.GuidedHub(mass=1.5), end=end, booms=(dataclasses.replace(
        a.booms[0], drive=S.LawDrive("pi/2 - theta", damping=0.3)),))
    x, y = (run.run_stages(A.assemble(sc), dt=2e-3).lockups[0] for sc in (a, b))
    assert x.time == pytest.approx(y.time, abs=1e-9) and x.w == pytest.approx(y.w, abs=1e-9)


@pytest.mark.parametrize("own_damper", [False, True])
def test_memo_spring_law_and_zeta(monkeypatch, own_damper):
    """The memo builder's rule: the Case's damper acts on top of a spring law.  Both ways give the
    built-in damped spring: an undamped law with Case.zeta, or a law with its own damper and zeta = 0."""
    monkeypatch.setattr(solver, "_NEWTON_RTOL", 1e-10)
    case = Case(k=0.3, zeta=0.05)
    c = 2 * case.zeta * case.k

    def law(theta, theta_dot):
        return case.k * (math.pi / 2 - theta) - (c * theta_dot if own_damper else 0.0)

    ref = deploy(case, n_el=2, dtau=5e-3)
    user = deploy(dataclasses.replace(case, zeta=0.0) if own_damper else case, n_el=2, dtau=5e-3, spring_law=law)
    assert user.tau_D == pytest.approx(ref.tau_D, abs=1e-9)
    assert user.w_lock == pytest.approx(ref.w_lock, abs=1e-9)
    assert memo_scenario(case, spring_law=law).booms[0].drive.damping == pytest.approx(c)


# --- the user's post-step hook ----------------------------------------------------------------

def test_on_step_is_called_for_every_kept_step_and_can_stop_the_run():
    sc = S.Scenario(hub=S.FreeHub(mass=2.0, inertia=0.3), end=S.End(2.0, event="all-locked", after=0.3),
                    booms=(law_boom(None, drive=S.SpringDrive(1.0, 0.05), lock_angle=math.pi / 2,
                                    latch=S.RigidLatch()),
                           law_boom(None, drive=S.SpringDrive(2.0), lock_angle=math.pi / 2, sense=1, length=0.7,
                                    latch=S.RigidLatch())),
                    solver=S.Solver(dt=2e-3))
    plain = simulate_scenario(sc)
    calls = []

    def mine(mbs, t):
        calls.append((t, np.array(mbs.systemData.GetODE2Coordinates())))

    r = simulate_scenario(sc, on_step=mine)
    assert [(x.boom, x.time) for x in r.lockups] == [(x.boom, x.time) for x in plain.lockups]   # the run's own hook works
    np.testing.assert_array_equal(r.series["w[0]"], plain.series["w[0]"])
    times = np.array([t for t, _ in calls])        # once per kept instant: t = 0, each step, each lock-up
    assert times[0] == 0.0 and np.all(np.diff(times) > 0)
    np.testing.assert_allclose(times, np.unique(r.t), rtol=0, atol=1e-12)   # the histories' instants
    for x in r.lockups:
        k = int(np.argmin(np.abs(times - x.time)))
        assert times[k] == x.time                                       # the located instant, with its state:
        q = calls[k][1]
        root = r.series[f"theta[{x.boom}]"][np.flatnonzero(r.t == x.time)[0]]
        assert root == pytest.approx(math.pi / 2, abs=1e-12) and np.all(np.isfinite(q))

    stopped = simulate_scenario(sc, on_step=lambda mbs, t: t < 0.5 - 1e-9)
    assert stopped.t[-1] == pytest.approx(0.5) and not stopped.lockups
    assert stopped.status.value == "no-lockup" and "stopped by on_step" in stopped.reason


def test_the_memo_models_simulate_takes_on_step_too():
    from boomdeploy.models import build_model, simulate, spec

    case = Case(k=1.0, zeta=0.02)
    ts = []
    d = simulate(build_model(spec(case, n_el=2)), case, dtau=1e-2, tau_max=5.0, on_step=lambda mbs, t: ts.append(t))
    assert d.locked
    np.testing.assert_allclose(ts, d.histories.tau, rtol=0, atol=1e-14)   # t = 0, every step, lock-up
    d = simulate(build_model(spec(case, n_el=2)), case, dtau=1e-2, tau_max=5.0, on_step=lambda mbs, t: t < 0.3)
    assert d.status.value == "no-lockup" and "on_step stopped" in d.reason


# --- SI through SIBoom --------------------------------------------------------------------------

BOOM = SIBoom(EI=1.0e6, L=6.4, m_boom=100.0, m_tip=500.0, m_hub_half=1000.0, kbar=2.0e4, c=3.0e3)


def test_siboom_round_trips_and_units():
    case = BOOM.case()
    back = SIBoom.from_case(case, EI=BOOM.EI, L=BOOM.L, m_boom=BOOM.m_boom)
    for f in dataclasses.fields(SIBoom):
        assert getattr(back, f.name) == pytest.approx(getattr(BOOM, f.name), rel=1e-12)
    again = back.case()
    for f in dataclasses.fields(Case):
        assert getattr(again, f.name) == pytest.approx(getattr(case, f.name), rel=1e-12)
    scales = BOOM.scales
    for kind in UNITS:
        assert BOOM.nondimensional(BOOM.si(2.5, kind), kind) == pytest.approx(2.5, rel=1e-15)
        assert scales.unit(kind) == BOOM.unit(kind)                 # a scenario's SI view is SIBoom's
    # the memo's units: time 1/omega_p, length L, force EI/L^2 (so a mass unit is EI/(L^3 omega_p^2),
    # and the boom's mass in it is k / H1, as models.build.units has it)
    assert BOOM.nondimensional(BOOM.m_boom, "mass") == pytest.approx(case.k / case.H1, rel=1e-12)
    assert BOOM.metres(1.0) == BOOM.L and BOOM.newtons(1.0) == pytest.approx(BOOM.EI / BOOM.L**2)
    assert BOOM.radians_per_second(1.0) == pytest.approx(BOOM.omega_p)
    assert BOOM.joules(1.0) == BOOM.newton_metres(1.0) == pytest.approx(BOOM.EI / BOOM.L)
    with pytest.raises(ParameterError, match="unit kind"):
        BOOM.si(1.0, "charge")


def test_si_scenario_is_the_memo_scenario_times_its_scales():
    """The same memo case run in SI (m, kg, s) and in the memo's units: every nondimensional output
    agrees to the Newton tolerance (far below the discretisation error), and the memo's answers times
    SIBoom's units are the SI run's (lock-up time, w, theta_dot)."""
    case = BOOM.case()
    nd = simulate_scenario(dataclasses.replace(memo_scenario(case, n_el=4, tau_max=5.0), solver=S.Solver(dt=2e-3)))
    si = simulate_scenario(si_scenario(BOOM, n_el=4, tau_max=5.0, dtau=2e-3))
    a, b = nd.columns(), si.columns(nondimensional=True)
    for name in a:
        if np.isnan(a[name]).all():          # M_latch: the run ends at the lock-up, before any latch reading
            assert np.isnan(b[name]).all(), name
            continue
        scale = max(1.0, np.nanmax(np.abs(a[name])))
        np.testing.assert_allclose(b[name], a[name], rtol=0, atol=2e-6 * scale, err_msg=name)
    (x,), (y,) = nd.lockups, si.lockups
    assert BOOM.seconds(x.time) == pytest.approx(y.time, rel=1e-7)
    assert BOOM.metres(x.w) == pytest.approx(y.w, rel=1e-5)
    assert BOOM.radians_per_second(x.theta_dot) == pytest.approx(y.theta_dot, rel=1e-6)
    d = deploy(case, n_el=4, dtau=2e-3, estimate=False, tau_max=5.0)       # today's API, the same run
    assert BOOM.seconds(d.tau_D) == pytest.approx(y.time, rel=1e-7)
    assert si.summary()["lockups"][0]["t"] == y.time                    # SI in the summary ...
    assert si.summary(nondimensional=True)["lockups"][0]["t"] == pytest.approx(x.time, rel=1e-7)   # ... or tau


def test_result_types_live_in_the_shared_home():
    import boomdeploy
    from boomdeploy import result
    from boomdeploy.models import ScenarioResult, outputs

    assert ScenarioResult is result.ScenarioResult is outputs.ScenarioResult is boomdeploy.ScenarioResult
    assert run.LockUp is result.LockUp and outputs.Shape is result.Shape
