"""Scenarios: validation, TOML, the memo's case as a scenario, and physics of general scenarios
(coarse meshes, short runs)."""
import dataclasses
import math
from dataclasses import replace
from pathlib import Path

import exudyn as exu
import numpy as np
import pytest
from exudyn.itemInterface import (CoordinateConstraint, MarkerBodyRigid, MarkerNodeCoordinate, MarkerNodeRigid,
                                  NodePoint2DSlope1, NodePointGround, NodeRigidBody2D, ObjectANCFCable2D,
                                  ObjectConnectorTorsionalSpringDamper, ObjectGenericODE2, ObjectGround,
                                  ObjectRigidBody2D)

from boomdeploy import Case, Concern, ParameterError
from boomdeploy import scenario as S
from boomdeploy.models import assembly as A
from boomdeploy.models import build_model, memo_scenario, run, solver, spec


def boom(**kw):
    base = dict(length=1.0, EI=1.0, mass_per_length=3.0, tip_mass=1.0, n_el=4, EA=1e5, drive=S.SpringDrive(1.0))
    base.update(kw)
    return S.Boom(**base)


# --- the description ---------------------------------------------------------------------------

def test_the_package_re_exports_every_public_name_of_its_modules():
    """``S.<name>`` for everything a module of boomdeploy/scenario/ defines without an underscore
    (the former single module's names all stay reachable so)."""
    import ast
    import importlib

    folder = Path(S.__file__).parent
    for path in sorted(folder.glob("[!_]*.py")):
        module = importlib.import_module(f"boomdeploy.scenario.{path.stem}")
        tree = ast.parse(path.read_text())
        defined = [n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))]
        defined += [t.id for n in tree.body if isinstance(n, ast.Assign) for t in n.targets if isinstance(t, ast.Name)]
        for name in (n for n in defined if not n.startswith("_")):
            assert name in S.__all__ and getattr(S, name) is getattr(module, name), (path.name, name)
    assert {"FixedHub", "HUBS", "LATCHES", "Boom", "read", "Scales", "write_scenario"} <= set(S.__all__)


@pytest.mark.parametrize("make, name", [
    (lambda: boom(length=-1.0), r"boom\[0\]\.length"),
    (lambda: boom(EI=float("nan")), r"boom\[0\]\.EI"),
    (lambda: boom(tip_mass=-0.1), r"boom\[0\]\.tip_mass"),
    (lambda: boom(direction=(0.0, 0.0)), r"boom\[0\]\.direction"),
    (lambda: boom(sense=2), r"boom\[0\]\.sense"),
    (lambda: boom(lock_angle=4.0), r"boom\[0\]\.lock_angle"),
    (lambda: boom(lock_angle=-1.0), r"boom\[0\]\.lock_angle must be in \[0, pi\]"),
    (lambda: boom(n_el=0), r"boom\[0\]\.n_el"),
    (lambda: boom(drive=S.SpringDrive(-1.0)), r"boom\[0\]\.drive\.stiffness"),
    (lambda: boom(drive=S.LawDrive("(pi/2 - theta)**1.5 + bogus")), r"boom\[0\]\.drive\.law.*bogus"),
    (lambda: boom(drive=S.LawDrive("theta +")), r"boom\[0\]\.drive\.law"),
    (lambda: boom(drive="spring"), r"boom\[0\]\.drive"),
    (lambda: boom(latch=S.SpringLatch(0.0)), r"boom\[0\]\.latch\.stiffness"),
])
def test_bad_boom_names_the_field(make, name):
    with pytest.raises(ParameterError, match=name):
        S.Scenario(hub=S.FixedHub(), booms=(make(),), end=S.End(1.0))


@pytest.mark.parametrize("kw, name", [
    (dict(hub=S.FreeHub(mass=1.0, inertia=0.0)), r"hub\.inertia"),
    (dict(hub=S.GuidedHub(mass=-1.0)), r"hub\.mass"),
    (dict(hub=S.PrescribedHub(angle="omega*t")), r"hub\.angle.*omega"),
    (dict(hub="fixed"), "hub"),
    (dict(booms=()), "booms"),
    (dict(end=S.End(0.0)), r"end\.time"),
    (dict(end=S.End(1.0, event="locked")), r"end\.event"),
    (dict(end=S.End(1.0, event="all-locked"), booms=(boom(lock_angle=0.0), boom(lock_angle=math.pi))),
     r"end\.event = 'all-locked' waits for a lock-up, and no boom can lock"),
])
def test_bad_scenario_names_the_field(kw, name):
    args = dict(hub=S.FixedHub(), booms=(boom(),), end=S.End(1.0))
    args.update(kw)
    with pytest.raises(ParameterError, match=name):
        S.Scenario(**args)


def tri_boom():
    return S.Scenario(
        hub=S.FreeHub(mass=2.0, inertia=0.3), name="tri",
        booms=tuple(boom(root=(0.1 * math.cos(a), 0.1 * math.sin(a)), direction=(math.cos(a), math.sin(a)),
                         drive=S.LawDrive("2*(pi/2 - theta) - 0.1*theta_dot"), latch=S.SpringLatch(50.0, 0.5))
                    for a in (0.0, 2 * math.pi / 3, 4 * math.pi / 3)),
        end=S.End(5.0, event="all-locked", after=1.0), scales=S.Scales(time=0.5))


def test_toml_round_trip(tmp_path):
    sc = tri_boom()
    S.write(sc, tmp_path / "tri.toml")
    back = S.read(tmp_path / "tri.toml")
    assert back == sc
    assert S.loads(S.dumps(memo_scenario(Case(k=0.5, m_R=2.0), full=True))) == memo_scenario(Case(k=0.5, m_R=2.0),
                                                                                               full=True)
    guided = S.Scenario(hub=S.GuidedHub(1.0, direction=(1.0, 1.0)), booms=(boom(direction=(3.0, -1.0)),), end=S.End(1))
    assert S.loads(S.dumps(guided)) == guided                          # a normalised direction, exactly


def test_toml_errors_name_the_key():
    text = S.dumps(tri_boom())
    with pytest.raises(ParameterError, match=r"boom\[0\].*stifness"):
        S.loads(text.replace("EI = 1.0", "EI = 1.0\nstifness = 3.0", 1))
    with pytest.raises(ParameterError, match=r"hub\.kind"):
        S.loads(text.replace('kind = "free"', 'kind = "floating"'))
    with pytest.raises(ParameterError, match="TOML"):
        S.loads("[hub\nkind = 1")
    with pytest.raises(ParameterError, match=r"^tri\.toml: boom\[0\]\.drive must be a table"):
        S.loads(text.replace("[boom.drive]", "drive = 'spring'\n[boom.junk]", 1), source="tri.toml")
    with pytest.raises(ParameterError, match=r"^tri\.toml: boom\[0\] needs EI$"):
        S.loads(text.replace("EI = 1.0\n", "", 1), source="tri.toml")
    with pytest.raises(ParameterError, match=r"^tri\.toml: hub \(free\) needs inertia$"):
        S.loads(text.replace("inertia = 0.3\n", "", 1), source="tri.toml")
    with pytest.raises(ParameterError, match=r"^tri\.toml: boom\[1\]\.EI must be > 0"):
        S.loads(text.replace("EI = 1.0", "EI = -1.0", 2).replace("EI = -1.0", "EI = 1.0", 1), source="tri.toml")
    with pytest.raises(ParameterError, match="Python function"):
        S.dumps(S.Scenario(hub=S.FixedHub(), booms=(boom(drive=S.LawDrive(lambda th, thd, t: 1.0)),), end=S.End(1)))


def test_a_law_that_turns_complex_names_itself():
    sc = S.Scenario(hub=S.FixedHub(), booms=(boom(drive=S.LawDrive("0.5*(pi/2 - theta)**1.5")),),
                    end=S.End(5.0, event="all-locked"))
    with pytest.raises(ParameterError, match=r"boom\[0\]\.drive\.law = '0\.5\*\(pi/2 - theta\)\*\*1\.5' failed at theta"):
        run.run_stages(A.assemble(sc), dt=5e-3)


@pytest.mark.parametrize("law, message", [
    ("sqrt(-1.0 - theta)", r"law = 'sqrt\(-1\.0 - theta\)' failed at theta = 0: ValueError"),   # only what it reads
    (lambda theta, theta_dot, t: math.nan, r"law = <lambda> is nan at theta = 0, theta_dot = 0, t = 0$"),
    (lambda x: 1.0, r"law = <lambda> failed at .*TypeError"),
    (lambda theta, theta_dot, t: "1", r"law = <lambda> failed at .*TypeError: it returned text, '1', not a number"),
])
def test_a_law_that_fails_at_the_start_names_itself(law, message):
    """Before the first step (the start accelerations evaluate the law through Exudyn's
    linearisation, not its solver) the law's own error, not Exudyn's wrapped one."""
    from boomdeploy.models.outputs import simulate_scenario

    sc = S.Scenario(hub=S.FixedHub(), booms=(boom(drive=S.LawDrive(law)),), end=S.End(1.0), solver=S.Solver(dt=1e-2))
    with pytest.raises(ParameterError, match=r"^boom\[0\]\.drive\." + message):
        simulate_scenario(sc)


def test_a_prescribed_hub_motion_that_fails_mid_run_names_itself():
    """Its expression runs inside Exudyn's offset user function, as a drive law does in its torque
    function: the same one-line ParameterError, not the solver's wrapped traceback."""
    from boomdeploy.models.outputs import simulate_scenario

    sc = S.Scenario(hub=S.PrescribedHub(angle="sqrt(1 - t)"), booms=(boom(lock_angle=0.0, drive=S.NoDrive()),),
                    end=S.End(2.0), solver=S.Solver(dt=1e-2))
    with pytest.raises(ParameterError, match=r"^hub\.angle = 'sqrt\(1 - t\)' failed at t = 1(\.0\d*)?: ValueError"):
        simulate_scenario(sc)


def test_a_run_is_saved_from_python_with_what_made_it(tmp_path):
    """scenario.write_scenario: what `simulate --out` writes, from the API; a Python law is
    recorded by its name (it has no TOML form), an expression by its text."""
    import json

    from boomdeploy.compare import files as compare_files
    from boomdeploy.models.outputs import simulate_scenario

    assert compare_files.write_scenario is S.write_scenario        # its former home, a deprecated alias
    write_scenario = S.write_scenario

    def push(theta, theta_dot, t):
        return 1.0 - theta

    sc = S.Scenario(hub=S.FixedHub(), booms=(boom(drive=S.LawDrive(push), latch=S.NoLatch()),), end=S.End(0.2),
                    solver=S.Solver(dt=1e-2))
    r = simulate_scenario(sc)
    files = write_scenario(r, tmp_path / "run", every=0.05)
    csv_path, json_path = files.csv, files.json
    assert files.shapes is None and not (tmp_path / "run_shapes.csv").exists()
    record = json.loads(json_path.read_text())
    assert record["parameters"]["boom"][0]["drive"]["law"] == {"python_function": push.__qualname__}
    assert record["provenance"]["boomdeploy"] and record["outputs"] == r.summary()["outputs"]
    lines = csv_path.read_text().splitlines()
    assert lines[0].startswith("# boomdeploy write_scenario run: {") and lines[1].startswith("# parameters: {")
    assert lines[2].startswith("t,stage,hub_x") and len(lines) - 3 == len(r.sampled(0.05).t) < len(r.t)


# --- the memo's case is one scenario ------------------------------------------------------------

def memo_half_by_hand(case, n_el):
    """The memo's half model written directly in Exudyn (independent of the scenario code): boom
    along +y on a hub guided along y (fixed for m_R = inf), spring to +x, scaled units."""
    m_boom = case.k / case.H1
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ground = mbs.AddObject(ObjectGround())
    gnode = mbs.AddNode(NodePointGround())
    gc = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=gnode, coordinate=0))
    if case.fixed_hub:
        hub_c, hub_r = [gc, gc], mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground))
    else:
        m = case.m_R * m_boom
        hub = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[0.0, 0.0, 0.0]))
        mbs.AddObject(ObjectRigidBody2D(nodeNumber=hub, mass=m, inertia=0.5 * m * 0.1**2))
        hub_c = [mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=hub, coordinate=c)) for c in (0, 1)]
        hub_r = mbs.AddMarker(MarkerNodeRigid(nodeNumber=hub))
        mbs.AddObject(CoordinateConstraint(markerNumbers=[gc, hub_c[0]]))
        mbs.AddObject(CoordinateConstraint(markerNumbers=[gc, mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=hub,
                                                                                                   coordinate=2))]))
    h = 1.0 / n_el
    nodes = [mbs.AddNode(NodePoint2DSlope1(referenceCoordinates=[0.0, i * h, 0.0, 1.0])) for i in range(n_el + 1)]
    for i in range(n_el):
        mbs.AddObject(ObjectANCFCable2D(nodeNumbers=[nodes[i], nodes[i + 1]], length=h, massPerLength=m_boom,
                                        bendingStiffness=1.0, axialStiffness=case.k / 3e-6))
    mbs.AddObject(ObjectGenericODE2(nodeNumbers=[nodes[-1]], massMatrix=np.diag([case.m_T * m_boom] * 2 + [0, 0]),
                                    stiffnessMatrix=np.zeros((4, 4)), dampingMatrix=np.zeros((4, 4))))
    for c in (0, 1):
        mbs.AddObject(CoordinateConstraint(markerNumbers=[hub_c[c], mbs.AddMarker(
            MarkerNodeCoordinate(nodeNumber=nodes[0], coordinate=c))]))
    mbs.AddObject(ObjectConnectorTorsionalSpringDamper(
        markerNumbers=[hub_r, mbs.AddMarker(MarkerNodeRigid(nodeNumber=nodes[0]))], stiffness=case.k,
        damping=2 * case.zeta * case.k))
    mbs.Assemble()
    return mbs


@pytest.mark.parametrize("case", [Case(k=2.0, zeta=0.05), Case(k=0.5, m_R=1.5, zeta=0.02)])
def test_memo_scenario_reproduces_an_exudyn_script_of_the_half_model(case):
    """Same settings, 200 fixed steps from rest: every coordinate agrees to 1e-12."""
    model = build_model(spec(case, n_el=4))
    by_hand = memo_half_by_hand(case, 4)
    states = []
    for mbs in (model.mbs, by_hand):
        ss = run.settings(2e-3, 0.0, 0.4, 0.8, scenario=model.scenario)
        exu.MainSolverImplicitSecondOrder().SolveSystem(mbs, ss)
        states.append(np.array(mbs.systemData.GetODE2Coordinates()))
    assert np.max(np.abs(states[0])) > 0.1
    np.testing.assert_allclose(states[0], states[1], rtol=0, atol=1e-12)


def test_symmetric_scenario_equals_the_half_model(monkeypatch):
    """Two mirror booms on a free hub, the pair turned by 30 degrees (no axis is special), against
    the half model: one boom on a hub guided along the symmetry axis with half the hub mass.  Two
    different systems: Newton is converged far below the 1e-9 compared (the default 1e-6 relative
    tolerance leaves ~3e-8 between them)."""
    monkeypatch.setattr(solver, "_NEWTON_RTOL", 1e-10)
    a = math.radians(30.0)
    axis = (-math.sin(a), math.cos(a))
    b = boom(direction=axis, drive=S.SpringDrive(1.0, 0.05))
    end = S.End(4.0, event="all-locked")
    full = S.Scenario(hub=S.FreeHub(mass=3.0, inertia=0.2), booms=(b, S.Boom(**{**b.__dict__, "sense": 1})), end=end)
    half = S.Scenario(hub=S.GuidedHub(mass=1.5, direction=axis), booms=(b,), end=end)
    rf, rh = (run.run_stages(A.assemble(sc), dt=2e-3) for sc in (full, half))
    assert [x.boom for x in rf.lockups] == [0, 1] and len(rh.lockups) == 1
    for x in rf.lockups:
        assert x.time == pytest.approx(rh.lockups[0].time, abs=1e-9)
        assert x.w == pytest.approx(rh.lockups[0].w, abs=1e-9)
    hub = rh.stages[0].data["hub.pose"][-1, 1:3]
    assert np.hypot(*hub) > 0.01                                          # the hub moved ...
    assert abs(hub[0] * axis[1] - hub[1] * axis[0]) < 1e-12               # ... along its guide
    np.testing.assert_allclose(rf.stages[0].data["hub.pose"][-1, 1:3], hub, atol=1e-9)


def test_three_equal_booms_on_a_fixed_hub_are_the_single_boom(monkeypatch):
    monkeypatch.setattr(solver, "_NEWTON_RTOL", 1e-10)   # as above: two systems, compared to 1e-8
    single = S.Scenario(hub=S.FixedHub(), booms=(boom(),), end=S.End(4.0, event="all-locked"))
    tri = S.Scenario(hub=S.FixedHub(), end=S.End(4.0, event="all-locked"),
                     booms=tuple(boom(root=(0.2 * math.cos(a), 0.2 * math.sin(a)), direction=(math.cos(a), math.sin(a)))
                                 for a in (0.3, 0.3 + 2 * math.pi / 3, 0.3 + 4 * math.pi / 3)))
    one = run.run_stages(A.assemble(single), dt=2e-3).lockups[0]
    three = run.run_stages(A.assemble(tri), dt=2e-3).lockups
    assert sorted(x.boom for x in three) == [0, 1, 2]
    for x in three:
        assert x.time == pytest.approx(one.time, abs=1e-8)
        assert x.w == pytest.approx(one.w, abs=1e-8)
        assert x.theta_dot == pytest.approx(one.theta_dot, abs=1e-6)


def unequal_on_free_hub(damping=0.0, latch=S.RigidLatch()):
    return S.Scenario(
        hub=S.FreeHub(mass=2.0, inertia=0.3), end=S.End(2.0),
        booms=(boom(root=(0.1, 0.0), direction=(0, 1), sense=-1, drive=S.SpringDrive(1.0, damping), latch=latch),
               boom(length=0.7, tip_mass=0.3, root=(-0.1, 0.05), direction=(-1, 1), sense=1,
                    drive=S.SpringDrive(2.0, damping), latch=latch),
               boom(length=1.2, mass_per_length=1.0, root=(0.0, -0.1), direction=(0, -1), sense=-1,
                    drive=S.TorqueDrive(1.5), latch=S.SpringLatch(30.0))))


def momenta(model, q, v, M):
    """Linear momentum (x, y) and angular momentum about the origin: u^T M v for the rigid motions u
    of the whole system at configuration q (M is constant: cables, point masses, rigid hub)."""
    n = len(q)
    ux, uy, ur = np.zeros(n), np.zeros(n), np.zeros(n)
    i = model.node_indices(model.hub_node)
    ux[i[0]], uy[i[1]], ur[i] = 1.0, 1.0, [-q[i[1]], q[i[0]], 1.0]
    for b in model.booms:
        for node, ref in zip(b.nodes, b.refs):
            j = model.node_indices(node)
            x = np.array(ref) + q[j]
            ux[j[0]], uy[j[1]], ur[j] = 1.0, 1.0, [-x[1], x[0], -x[3], x[2]]
    return np.array([ux @ M @ v, uy @ M @ v, ur @ M @ v])


def record_momenta(monkeypatch, model):
    ss = run.settings(1.0, 0.0, 1.0, 0.8)
    M = np.asarray(model.mbs.ComputeLinearizedSystem(ss)[0])
    out = []
    call = run.StepWatch.__call__

    def watched(self, mbs, t):
        sd = mbs.systemData
        q, v = np.array(sd.GetODE2Coordinates()), np.array(sd.GetODE2Coordinates_t())
        out.append([*momenta(model, q, v, M), 0.5 * v @ M @ v])
        return call(self, mbs, t)

    monkeypatch.setattr(run.StepWatch, "__call__", watched)
    return out


def test_unequal_booms_on_a_free_hub_lock_at_different_times_and_keep_linear_momentum(monkeypatch):
    model = A.assemble(unequal_on_free_hub())
    rec = record_momenta(monkeypatch, model)
    r = run.run_stages(model, dt=2e-3)
    times = [x.time for x in r.lockups]
    assert [x.boom for x in r.lockups] == [1, 2, 0] and min(np.diff(times)) > 0.05
    for x, stage in zip(r.lockups, r.stages):   # each located to full precision, relative to the hub
        b = model.booms[x.boom]
        hub = stage.data["hub.pose"][-1, 1:]
        hub_t = stage.data["hub.rate"][-1, 1:]
        theta = A.root_angle(b, stage.data[f"{b.index}.root"][-1, 1:], stage.data[f"{b.index}.root_t"][-1, 1:],
                             hub, hub_t)[0]
        assert theta == pytest.approx(b.boom.lock_angle, abs=1e-12)
    assert abs(r.stages[-1].data["hub.pose"][-1, 3]) > 0.05                # the hub turned
    P = np.array(rec)
    scale = np.sqrt(2 * P[:, 3].max() * sum(b.mass + b.tip_mass for b in model.scenario.booms))
    assert np.max(np.abs(P[:, :2])) < 1e-9 * scale
    assert len(r.stages) == 4


def test_free_hub_angular_momentum_converges_with_the_step(monkeypatch):
    """Generalized-alpha keeps linear momentum exactly but angular momentum only to its order
    (Simo & Tarnow 1992): before the first lock-up, without dampers, its drift shrinks as dt is
    halved (relative to sqrt(2 E_kin J), J = sum of (boom + tip mass) L^2)."""
    drift = []
    for dt in (4e-3, 2e-3, 1e-3):
        sc = unequal_on_free_hub()
        sc = S.Scenario(hub=sc.hub, booms=sc.booms, end=S.End(0.8))
        model = A.assemble(sc)
        rec = record_momenta(monkeypatch, model)
        run.run_stages(model, dt=dt)
        P = np.array(rec)
        J = sum((b.mass + b.tip_mass) * b.length**2 for b in sc.booms)
        drift.append(np.max(np.abs(P[:, 2])) / np.sqrt(2 * P[:, 3].max() * J))
        monkeypatch.undo()
    assert drift[0] > 1.8 * drift[1] > 1.8 ** 2 * drift[2]
    assert drift[2] < 1e-4


def test_free_hub_without_dampers_energy_drift_converges():
    """Unequal booms on a free hub, spring and torque drives, no dampers, no algorithmic
    dissipation (rho_inf = 1): kinetic + strain + spring energy - the torque drive's work, after
    the first step (whose own loss, 1.2e-2, 3.8e-3, 1.0e-3, 2.6e-4 at dt = 2e-3 ... 2.5e-4, is the
    start accelerations': second order), drifts with generalized-alpha
    until t = 0.8 (before the first lock-up) by 8.1e-3, 4.0e-3, 1.4e-3 at dt = 2e-3, 1e-3, 5e-4 (of a kinetic
    energy ~4): the integrator's error, between first and second order at these steps.  Velocity
    Verlet keeps it without drift (next test)."""
    from boomdeploy.models.outputs import simulate_scenario

    sc = unequal_on_free_hub()
    drift, first = [], []
    for dt in (2e-3, 1e-3):
        r = simulate_scenario(S.Scenario(hub=sc.hub, booms=sc.booms, end=S.End(0.8),
                                         solver=S.Solver(dt=dt, spectral_radius=1.0)))
        assert not r.lockups
        s = r.series
        work = sc.booms[2].drive.torque * s["theta[2]"]
        E = s["kinetic_energy"] + s["strain_energy"] + s["spring_energy"] - work
        drift.append(np.max(np.abs(E[2:] - E[2])) / np.max(s["kinetic_energy"]))
        first.append(abs(E[1] - E[0]) / np.max(s["kinetic_energy"]))
    assert drift[1] < 0.6 * drift[0] and drift[1] < 1e-2
    assert first[1] < 0.4 * first[0]          # the start's own error (1.2e-2, 3.8e-3): second order


def test_prescribed_hub_at_constant_velocity_carries_the_boom_undeformed():
    """Galilean invariance: a clamped boom on a hub moving at constant velocity along a turned
    line starts with the hub's velocity (start_state) and stays straight."""
    from boomdeploy.models.outputs import simulate_scenario

    sc = S.Scenario(hub=S.PrescribedHub(x="0.3*t", y="-0.4*t + 0.1", angle="0.5"),
                    booms=(boom(lock_angle=0.0, drive=S.NoDrive(), direction=(1.0, 0.0), root=(0.1, 0.0)),),
                    end=S.End(1.0), solver=S.Solver(dt=5e-3))
    r = simulate_scenario(sc)
    assert r.status.value == "locked" and not r.lockups               # clamped from the start
    np.testing.assert_allclose(r.series["hub_x"], 0.3 * r.t, atol=1e-12)
    np.testing.assert_allclose(r.series["hub_y"], -0.4 * r.t + 0.1, atol=1e-12)
    assert np.max(np.abs(r.series["w[0]"])) < 1e-9
    np.testing.assert_allclose(r.series["tip_x_hub[0]"], 1.1, atol=1e-9)   # root at 0.1, length 1
    # a prescribed hub has no mass: the momenta and energy are the boom's and tip's alone
    m = sc.booms[0].mass + sc.booms[0].tip_mass
    np.testing.assert_allclose(r.series["P_x"], 0.3 * m, rtol=1e-9)
    np.testing.assert_allclose(r.series["P_y"], -0.4 * m, rtol=1e-9)
    np.testing.assert_allclose(r.series["kinetic_energy"], 0.5 * m * 0.25, rtol=1e-9)


def test_no_latch_records_the_event_and_the_first_locked_end():
    """NoLatch: the boom passes its lock angle (recorded) and its spring pulls it back; the run
    ends 0.2 after the first lock-up."""
    from boomdeploy.models.outputs import simulate_scenario

    sc = S.Scenario(hub=S.FixedHub(), booms=(boom(latch=S.NoLatch()), boom(direction=(0.0, -1.0), drive=S.SpringDrive(0.5))),
                    end=S.End(5.0, event="first-locked", after=0.2), solver=S.Solver(dt=2e-3))
    r = simulate_scenario(sc)
    (x,) = r.lockups
    assert x.boom == 0 and r.t[-1] == pytest.approx(x.time + 0.2)
    theta = r.series["theta[0]"]
    assert np.max(theta) > math.pi / 2 + 1e-2 and theta[-1] < np.max(theta) - 1e-2   # past it, and back
    assert r.status.value == "no-lockup"                                 # boom 1 still deploying


def test_root_moment_is_exudyns_curvature():
    """M_root of the outputs (the Hermite centre line's r' x r'' / |r'|^2 at the root, over all
    samples at once) is Exudyn's own CurvatureLocal of the first element, state by state."""
    from boomdeploy.models import outputs as O

    model = A.assemble(unequal_on_free_hub())
    states = []
    run.run_stages(model, states=states)
    t, stage, series = O.histories(model, states, {})
    sd, vis = model.mbs.systemData, exu.ConfigurationType.Visualization
    for b in model.booms:
        for k in range(0, len(states), 97):
            sd.SetODE2Coordinates(states[k][2].tolist(), configuration=vis)
            kappa = model.mbs.GetObjectOutputBody(b.elements[0], exu.OutputVariableType.CurvatureLocal,
                                                  [0.0, 0.0, 0.0], configuration=vis)
            assert series[f"M_root[{b.index}]"][k] == pytest.approx(-b.sense * b.boom.EI * np.ravel(kappa)[0],
                                                                    rel=1e-12, abs=1e-12)


def verlet_free_hub(end, dt, latch=S.SpringLatch(30.0)):
    sc = unequal_on_free_hub()
    return S.Scenario(hub=sc.hub, booms=tuple(dataclasses.replace(b, latch=latch) for b in sc.booms),
                      end=S.End(end), solver=S.Solver(dt=dt, method="verlet"))


def test_verlet_keeps_momenta_to_round_off_through_every_lock_up():
    """Solver method 'verlet' (symplectic, constant mass matrix, internal frame-indifferent forces:
    scenario.Solver): unequal booms on a free hub, three drives, spring latches, the three booms
    locking at different times; linear and angular momentum about the origin stay at their start
    values (zero) to round-off relative to sqrt(2 E_kin J), J = sum of (boom + tip) mass L^2."""
    from boomdeploy.models.outputs import simulate_scenario

    sc = verlet_free_hub(1.2, 8e-5)
    r = simulate_scenario(sc)
    assert [x.boom for x in r.lockups] == [1, 2, 0]
    s = r.series
    scale = np.sqrt(2 * s["kinetic_energy"].max() * sum((b.mass + b.tip_mass) * b.length**2 for b in sc.booms))
    assert abs(s["hub_angle"][-1]) > 0.5            # the hub turned
    for q in ("P_x", "P_y", "H"):
        assert np.max(np.abs(s[q])) < 1e-12 * scale, q


@pytest.mark.slow
def test_verlet_energy_error_is_bounded_and_second_order():
    """Without dampers, kinetic + strain (the cable's own Gauss rules) + spring + root-pin energy -
    the torque drive's work, until the first lock-up: with velocity Verlet its error has no drift
    and falls 4x when dt halves (measured 1.3e-4, 3.1e-5 of the kinetic energy at dt = 1e-4,
    5e-5 with VERLET_SAFETY raised)."""
    from boomdeploy.models.outputs import simulate_scenario

    err = []
    for dt in (8e-5, 4e-5):
        sc = verlet_free_hub(0.8, dt)
        r = simulate_scenario(sc)
        assert not r.lockups
        s = r.series
        E = s["kinetic_energy"] + s["strain_energy"] + s["spring_energy"] - sc.booms[2].drive.torque * s["theta[2]"]
        err.append(np.max(np.abs(E - E[0])) / s["kinetic_energy"].max())
    assert err[1] < 0.35 * err[0] and err[0] < 1e-3


@pytest.mark.slow
def test_verlet_agrees_with_generalized_alpha_on_the_memos_case():
    """The memo's half model on a fixed hub (k = 1, m_T = 1, zeta = 0.02, n_el = 4): lock-up time
    and tip deflection with the root pin a spring and velocity Verlet against the implicit model
    with its joint.  Measured: tau_D 1.734835 / 1.734830 (generalized-alpha, dt 2.5e-4 / 1.25e-4)
    and 1.734858 / 1.734861 (Verlet, dt 3e-5 / 1.5e-5); w_lock within 1e-6."""
    from boomdeploy.models.outputs import simulate_scenario

    base = memo_scenario(Case(k=1.0, m_T=1.0, zeta=0.02), n_el=4, tau_max=3.0)
    booms = tuple(dataclasses.replace(b, latch=S.NoLatch()) for b in base.booms)
    lock = {}
    for method, dt in (("generalized-alpha", 2.5e-4), ("verlet", 3e-5)):
        sc = S.Scenario(hub=base.hub, booms=booms, end=S.End(3.0, event="first-locked"),
                        solver=S.Solver(dt=dt, method=method))
        lock[method] = simulate_scenario(sc).lockups[0]
    assert lock["verlet"].time == pytest.approx(lock["generalized-alpha"].time, abs=1e-4)
    assert lock["verlet"].w == pytest.approx(lock["generalized-alpha"].w, abs=1e-4)


@pytest.mark.parametrize("make, name", [
    (lambda: verlet_free_hub(0.8, 8e-5, latch=S.RigidLatch()), r"boom\[0\]\.latch.*SpringLatch"),
    (lambda: S.Scenario(hub=S.GuidedHub(mass=1.0), booms=(boom(),), end=S.End(1.0),
                        solver=S.Solver(method="verlet")), r"hub must be fixed or free"),
    (lambda: S.Solver(method="rk4").check(), r"solver\.method.*generalized-alpha, verlet"),
])
def test_verlet_refuses_what_it_cannot_solve(make, name):
    with pytest.raises(ParameterError, match=name):
        make()


PARTS = {"fixed": S.FixedHub(), "guided": S.GuidedHub(mass=1.0), "free": S.FreeHub(mass=1.0, inertia=1.0),
         "prescribed": S.PrescribedHub(y="0.1*t"), "rigid": S.RigidLatch(), "spring": S.SpringLatch(stiffness=10.0),
         "none": S.NoLatch()}


def test_every_hub_and_latch_kind_declares_whether_it_is_constrained():
    assert set(PARTS) == set(S.HUBS) | set(S.LATCHES)                  # a new kind is added here too
    assert [k for k, c in S.HUBS.items() if c.constrained] == ["guided", "prescribed"]
    assert [k for k, c in S.LATCHES.items() if c.constrained] == ["rigid"]


@pytest.mark.parametrize("kind", sorted(PARTS))
def test_verlet_takes_exactly_the_parts_that_need_no_constraint(kind):
    """The explicit method's check reads the parts' declaration, not their types."""
    part = PARTS[kind]
    hub, latch = (part, S.NoLatch()) if type(part) in S.HUBS.values() else (S.FixedHub(), part)

    def make():
        return S.Scenario(hub=hub, booms=(boom(latch=latch),), end=S.End(1.0), solver=S.Solver(method="verlet"))

    if not part.constrained:
        assert make().solver.explicit
        return
    where = r"the hub must be fixed or free, got" if part is hub else r"boom\[0\]\.latch: .* a rigid latch cannot engage"
    with pytest.raises(ParameterError, match=where):
        make()


def test_verlet_refuses_an_unstable_step():
    from boomdeploy.models.outputs import simulate_scenario

    with pytest.raises(ParameterError, match=r"solver\.dt = 0\.001 is above velocity Verlet's stable step"):
        simulate_scenario(verlet_free_hub(0.8, 1e-3))



@pytest.mark.parametrize("mu", [0.0, 0.1, 1.0, 10.0])
def test_clamped_frequency_is_the_cantilevers_within_rayleighs_bound(mu):
    """Boom.clamped_frequency (Rayleigh, static tip-load shape) against the root beta of the
    Euler-Bernoulli cantilever with a tip mass mu m L: 1 + cos b cosh b + mu b (cos b sinh b -
    sin b cosh b) = 0, omega = b^2 sqrt(EI / (m L^4)); Rayleigh's quotient is an upper bound."""
    from scipy.optimize import brentq

    m, L, EI = 2.0, 3.0, 5.0
    b = S.Boom(length=L, EI=EI, mass_per_length=m, tip_mass=mu * m * L)
    f = lambda x: 1 + math.cos(x) * math.cosh(x) + mu * x * (math.cos(x) * math.sinh(x) - math.sin(x) * math.cosh(x))  # noqa: E731
    beta = brentq(f, 0.05, 1.9)
    exact = beta**2 * math.sqrt(EI / (m * L**4))
    assert 1.0 <= b.clamped_frequency / exact <= 1.016


def test_a_step_too_coarse_for_the_first_mode_is_warned():
    """dt above 1/20 of a boom's first clamped period: the result says so (RESOLUTION, naming the
    boom and the step to use); the cookbook's steps are fine."""
    from boomdeploy.models.outputs import STEPS_PER_PERIOD, step_warnings

    b = S.Boom(length=1.0, EI=1.0, mass_per_length=1.0, tip_mass=1.0, n_el=2)
    period = 2 * math.pi / b.clamped_frequency
    fine = S.Scenario(hub=S.FixedHub(), booms=(b,), end=S.End(1.0), solver=S.Solver(dt=0.9 * period / STEPS_PER_PERIOD))
    coarse = replace(fine, solver=S.Solver(dt=1.1 * period / STEPS_PER_PERIOD))
    assert step_warnings(fine) == ()
    (w,) = step_warnings(coarse)
    assert w.kind is Concern.RESOLUTION and "boom 0" in w.message and f"{period / STEPS_PER_PERIOD:.3g}" in w.message
    for f in sorted((Path(__file__).parents[1] / "examples").glob("*.toml")):
        assert step_warnings(S.read(f)) == (), f.name


def test_latch_moment_is_the_spring_latch_law_at_every_row():
    """M_latch (the latch sensor, per row of the histories) is the moment the spring latch
    applies to the root, -k (theta - lock angle) - c theta_dot (it had the opposite sign), at
    the same row, for a torque-driven and a spring-driven boom on a hub guided at 45 degrees;
    t repeats only at the lock-ups (before and after)."""
    from boomdeploy.models.outputs import simulate_scenario

    booms = (S.Boom(length=1.2, EI=2.0, mass_per_length=2.0, tip_mass=0.5, n_el=4, root=(0.1, 0.0),
                    direction=(1.0, 0.0), sense=1, drive=S.TorqueDrive(1.5),
                    latch=S.SpringLatch(stiffness=80.0, damping=0.8)),
             S.Boom(length=0.8, EI=1.0, mass_per_length=3.0, tip_mass=0.2, n_el=4, root=(-0.1, 0.0),
                    direction=(-1.0, 0.0), sense=-1, drive=S.SpringDrive(2.0, 0.05),
                    latch=S.SpringLatch(stiffness=50.0, damping=0.5)))
    sc = S.Scenario(hub=S.GuidedHub(mass=3.0, direction=(0.5**0.5, 0.5**0.5)), booms=booms,
                    end=S.End(4.0, event="all-locked", after=0.3), solver=S.Solver(dt=2e-3))
    r = simulate_scenario(sc)
    assert len(r.lockups) == 2
    for k, b in enumerate(booms):
        ml = r.series[f"M_latch[{k}]"]
        on = np.isfinite(ml)
        law = -b.latch.stiffness * (r.series[f"theta[{k}]"] - b.lock_angle) - b.latch.damping * r.series[f"theta_dot[{k}]"]
        assert on.sum() > 100 and np.max(np.abs(ml[on] - law[on])) < 1e-12 * np.max(np.abs(law[on]))
    repeats = r.t[1:][np.diff(r.t) == 0]
    np.testing.assert_allclose(repeats, sorted(x.time for x in r.lockups), rtol=0, atol=1e-12)


def test_a_quoted_number_or_a_syntax_error_in_a_scenario_file_is_named(tmp_path):
    """mass_per_length = "3" is text, not a number (it was taken as 3.0); a TOML syntax error
    names the file; a NaN is "not a finite number"."""
    text = '[hub]\nkind = "fixed"\n[end]\ntime = 1.0\n[[boom]]\nlength = 1.0\nEI = 1.0\nmass_per_length = "3"\n'
    with pytest.raises(ParameterError, match=r"boom\[0\]\.mass_per_length must be a number, got '3'"):
        S.loads(text)
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace('"3"', "3").replace("[end]", "[end"))
    with pytest.raises(ParameterError, match=r"bad\.toml: not a TOML file"):
        S.read(bad)
    with pytest.raises(ParameterError, match="k must be a finite number, got nan"):
        Case(k=float("nan"))
    with pytest.raises(ParameterError, match="k must be a number, got '1'"):
        Case(k="1")


def test_latch_moment_converges_to_the_root_moment_after_each_lock_up():
    """Rigid and spring latches alike: M_latch is finite in every row after a boom's lock-up,
    the later lock-up instants included (that row of the stage had no latch reading), and it
    converges to M_root with the mesh (the two differ by the root element's inertia and
    discretisation): RMS difference 0.04-0.12 of M_root's RMS at n_el 8, 0.004-0.034 at 16."""
    from boomdeploy.models.outputs import simulate_scenario

    rms = {}
    for n_el in (8, 16):
        sc = unequal_on_free_hub(damping=0.05)
        r = simulate_scenario(replace(sc, booms=tuple(replace(b, n_el=n_el) for b in sc.booms)))
        order = sorted(x.time for x in r.lockups)
        assert len(set(order)) == 3
        for x in r.lockups:
            k = x.boom
            after = r.stage >= 1 + order.index(x.time)
            ml, M_root = r.series[f"M_latch[{k}]"], r.series[f"M_root[{k}]"][after]
            assert np.all(np.isfinite(ml[after])) and not np.isfinite(ml[~after]).any()
            rms[n_el, k] = np.sqrt(np.mean((ml[after] - M_root) ** 2) / np.mean(M_root**2))
            if n_el == 16:
                assert np.dot(ml[after], M_root) / np.dot(M_root, M_root) == pytest.approx(1.0, abs=0.01)
    for k in range(3):
        assert rms[16, k] < 0.05 and rms[8, k] > 2.5 * rms[16, k], (k, rms)


def test_root_angle_is_followed_through_a_half_turn():
    """theta is continuous where atan2 wraps at pi (run.RootAngles, outputs.histories): a boom
    turned backwards by a torque through three turns never latches (it was a false lock-up at
    the wrap, reported FAILED), and an undamped spring relaxed at 2 rad swings the boom to
    ~4 rad and back with its energy kept to the integrator's dissipation (the spring's
    potential jumped by 12 at the wrap against a total of 2); and the same below the lock angle
    by more than pi."""
    from boomdeploy.models.outputs import simulate_scenario

    back = S.Boom(length=1.0, EI=5.0, mass_per_length=1.0, tip_mass=0.5, n_el=4, drive=S.TorqueDrive(-2.0))
    r = simulate_scenario(S.Scenario(hub=S.FixedHub(), booms=(back,), end=S.End(4.0), solver=S.Solver(dt=2e-3)))
    theta = r.series["theta[0]"]
    assert r.status.value == "no-lockup" and not r.lockups and theta[-1] < -6 * math.pi
    assert np.max(np.abs(np.diff(theta))) < 0.05
    swing = S.Boom(length=1.0, EI=5.0, mass_per_length=1.0, tip_mass=0.5, n_el=4, latch=S.NoLatch(),
                   drive=S.SpringDrive(1.0, neutral=2.0))
    r = simulate_scenario(S.Scenario(hub=S.FixedHub(), booms=(swing,), end=S.End(6.0), solver=S.Solver(dt=1e-3)))
    c = r.columns()
    E = c["kinetic_energy"] + c["strain_energy"] + c["spring_energy"]
    assert c["theta[0]"].max() > math.pi + 0.7 and np.max(np.abs(np.diff(c["theta[0]"]))) < 0.05
    assert np.ptp(E) < 0.01 * E[0]
    # relaxed at -1 rad: the boom swings to -2 and back, beyond lock_angle - pi = -pi/2, where the
    # drive's own angle (about the lock direction) wrapped: its torque jumped and the boom spun away
    # to theta = -35; each drive now measures its angle continuously (assembly, NodeGenericData)
    for drive in (S.SpringDrive(1.0, neutral=-1.0), S.LawDrive("-1 - theta")):
        r = simulate_scenario(S.Scenario(hub=S.FixedHub(), booms=(replace(swing, drive=drive),), end=S.End(6.0),
                                         solver=S.Solver(dt=1e-3)))
        theta = r.series["theta[0]"]
        assert theta.min() == pytest.approx(-2.0, abs=0.05) and theta.max() < 1e-9
    c = r.columns()                      # the law's energy: its potential (1 + theta)^2 / 2 by hand
    E = c["kinetic_energy"] + c["strain_energy"] + 0.5 * (1 + c["theta[0]"]) ** 2
    assert np.ptp(E) < 0.01 * E[0]


def test_shapes_at_one_instant_or_several_within_the_run():
    """shapes_at takes one instant or several, each in [0, end.time] (a scalar was a bare
    TypeError; an instant after the end silently gave the last step's shape)."""
    from boomdeploy.models.outputs import simulate_scenario

    sc = S.Scenario(hub=S.FixedHub(), booms=(boom(),), end=S.End(0.2), solver=S.Solver(dt=1e-2))
    (one,) = simulate_scenario(sc, shapes_at=0.1).shapes
    assert one.t == pytest.approx(0.1) and len(one.x) == sc.booms[0].n_el + 1
    for bad, message in ((-0.1, r"shapes_at must be in \[0, end.time = 0.2\], got -0.1"),
                         ([0.1, 5.0], "got 5"), (0.2000001, "got 0.2000001"), ("soon", "shapes_at must be a number")):
        with pytest.raises(ParameterError, match=message):
            simulate_scenario(sc, shapes_at=bad)


def test_a_spring_latch_and_verlet_measure_their_angle_continuously():
    """A soft spring latch (k = 0.3) that a torque-driven boom overshoots beyond lock angle + pi:
    its torque stays the law -k (theta - lock) and the locked boom keeps its energy (the latch's
    angle wrapped there: its torque jumped by 2 pi k and the boom spun to theta = 10).  Velocity
    Verlet, which runs no Newton iteration, follows a spring relaxed at 3 rad through theta = 6
    with its energy kept to its own order."""
    from boomdeploy.models.outputs import simulate_scenario

    b = S.Boom(length=1.0, EI=5.0, mass_per_length=1.0, tip_mass=0.5, n_el=4, drive=S.TorqueDrive(1.0),
               latch=S.SpringLatch(0.3, 0.0))
    c = simulate_scenario(S.Scenario(hub=S.FixedHub(), booms=(b,), end=S.End(8.0), solver=S.Solver(dt=1e-3))).columns()
    post = c["stage"] >= 1
    theta = c["theta[0]"][post]
    assert theta.max() > b.lock_angle + math.pi + 0.02 and theta.min() < b.lock_angle - 0.3
    np.testing.assert_allclose(c["M_latch[0]"][post], -0.3 * (theta - b.lock_angle), rtol=0, atol=1e-12)
    E = (c["kinetic_energy"] + c["strain_energy"] + c["spring_energy"])[post]
    assert np.ptp(E) < 0.01 * E[0]
    swing = S.Boom(length=1.0, EI=5.0, mass_per_length=1.0, tip_mass=0.5, n_el=4, EA=2e3, latch=S.NoLatch(),
                   drive=S.SpringDrive(1.0, neutral=3.0))
    c = simulate_scenario(S.Scenario(hub=S.FixedHub(), booms=(swing,), end=S.End(6.0),
                                     solver=S.Solver(dt=4e-4, method="verlet"))).columns()
    E = c["kinetic_energy"] + c["strain_energy"] + c["spring_energy"]
    assert c["theta[0]"].max() == pytest.approx(6.0, abs=0.1) and np.ptp(E) < 0.005 * E[0]


def test_a_users_post_step_function_that_is_no_function_or_fails_is_named():
    """on_step = 3, or one that raises: a ParameterError naming on_step (and t), not FAILED with
    Exudyn's wrapped traceback as the reason."""
    from boomdeploy.models.outputs import simulate_scenario

    sc = S.Scenario(hub=S.FixedHub(), booms=(boom(),), end=S.End(1.0), solver=S.Solver(dt=1e-2))
    with pytest.raises(ParameterError, match=r"on_step must be a function on_step\(mbs, t\), got 3"):
        simulate_scenario(sc, on_step=3)

    def fails(mbs, t):
        if t > 0.255:      # the first step after 0.25 (a step's time may be 0.25 + round-off)
            raise RuntimeError("sensor offline")

    with pytest.raises(S.LawFailure, match=r"^on_step failed at t = 0.26: RuntimeError: sensor offline$"):
        simulate_scenario(sc, on_step=fails)


@pytest.mark.parametrize("text", ["2*(pi/2 - theta\n) - 0.1*theta_dot", "1 - theta\t"])
def test_any_valid_scenario_is_written_as_toml_that_reads_back(tmp_path, text):
    """Strings with newlines, tabs and control characters are escaped (write succeeded, read then
    failed on the raw newline); a file that is not UTF-8 text is named, as other bad files are."""
    sc = S.Scenario(hub=S.FixedHub(), end=S.End(1.0), name="bell\x07 and del\x7f\nsecond line",
                    booms=(boom(drive=S.LawDrive(text)),))
    S.write(sc, tmp_path / "s.toml")
    assert S.read(tmp_path / "s.toml") == sc
    (tmp_path / "u16.toml").write_bytes('[hub]\nkind = "fixed"\n'.encode("utf-16"))
    with pytest.raises(ParameterError, match=r"u16\.toml: not a TOML file: not UTF-8 text"):
        S.read(tmp_path / "u16.toml")
