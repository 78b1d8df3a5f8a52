"""The scenario cookbook (examples/*.toml) through the CLI (`boomdeploy simulate`) and the API:
each file runs, and the physics each one shows holds."""
import json
from dataclasses import replace
import math
from pathlib import Path

import numpy as np
import pytest

from boomdeploy import scenario as S
from boomdeploy.cli import main
from boomdeploy.models.outputs import simulate_scenario

EXAMPLES = Path(__file__).parents[1] / "examples"


def simulate_json(capsys, name, *extra):
    code = main(["simulate", str(EXAMPLES / name), "--json", *extra])
    return code, json.loads(capsys.readouterr().out)


def test_tri_boom_is_symmetric(capsys):
    code, d = simulate_json(capsys, "tri_boom.toml")
    assert code == 0 and d["status"] == "locked"
    times = [x["t"] for x in d["lockups"]]
    assert sorted(x["boom"] for x in d["lockups"]) == [0, 1, 2]
    assert max(times) - min(times) < 1e-9                       # 120-degree symmetry: together
    for name in ("hub_x", "hub_y", "P_x", "P_y"):               # ... so the hub only turns
        assert max(abs(d["outputs"][name]["min"]), abs(d["outputs"][name]["max"])) < 1e-12
    assert d["outputs"]["hub_angle"]["max"] > 0.5               # against the booms' clockwise turn
    for key in ("min", "t_min", "max", "t_max", "final"):
        assert math.isfinite(d["outputs"]["w[0]"][key])


def test_unequal_booms_lock_apart_and_the_hub_recoils(capsys, tmp_path):
    code, d = simulate_json(capsys, "unequal_booms.toml", "--out", str(tmp_path))
    assert code == 0
    (short, t_short), (long_, t_long) = [(x["boom"], x["t"]) for x in d["lockups"]]
    assert (short, long_) == (1, 0) and t_long - t_short > 0.3
    assert abs(d["outputs"]["hub_angle"]["final"]) > 0.1
    # the files: histories after their provenance and parameters lines, the summary with both;
    # the parameters rebuild the scenario that was run, so a lost or edited TOML loses nothing
    lines = (tmp_path / "unequal_booms.csv").read_text().splitlines()
    assert lines[0].startswith("# boomdeploy simulate unequal_booms.toml") and '"source"' in lines[0]
    assert lines[1].startswith("# parameters: ")
    run = S.read(EXAMPLES / "unequal_booms.toml")
    assert S.from_dict(json.loads(lines[1][len("# parameters: "):])) == run
    header = lines[2].split(",")
    assert header[:2] == ["t", "stage"] and "theta[1]" in header and "M_latch[0]" in header
    saved = json.loads((tmp_path / "unequal_booms.json").read_text())
    assert saved["lockups"] == d["lockups"] and saved["provenance"]["exudyn"]
    assert S.from_dict(saved["parameters"]) == run and d["provenance"] == saved["provenance"]


def test_every_thins_the_written_histories_and_keeps_each_lock_up(capsys, tmp_path):
    """--every 0.05: one CSV row per 0.05 of time and both rows of each lock-up instant (the end of
    one stage, the start of the next), the first and last step too; the summary still reads every
    step, so it is unchanged."""
    def rows(folder):
        lines = [x for x in (folder / "unequal_booms.csv").read_text().splitlines() if not x.startswith("#")]
        assert lines[0].startswith("t,stage,")
        return np.array([[float(v) for v in x.split(",")[:2]] for x in lines[1:]]).T

    _, full = simulate_json(capsys, "unequal_booms.toml", "--out", str(tmp_path / "all"))
    code, d = simulate_json(capsys, "unequal_booms.toml", "--out", str(tmp_path / "few"), "--every", "0.05")
    assert code == 0 and d["outputs"] == full["outputs"]
    (t_all, _), (t, stage) = rows(tmp_path / "all"), rows(tmp_path / "few")
    dt = S.read(EXAMPLES / "unequal_booms.toml").dt
    assert len(t) <= t_all[-1] / 0.05 + 2 * len(d["lockups"]) + 2 < len(t_all) / 10
    assert (t[0], t[-1]) == (t_all[0], t_all[-1]) and np.all(np.diff(t) >= 0)
    assert np.max(np.diff(t)) < 0.05 + dt + 1e-12
    for x in d["lockups"]:                                      # the lock-up instant, on both stages
        at = np.flatnonzero(np.isclose(t, x["t"], rtol=0, atol=1e-12))
        assert len(at) == 2 and stage[at[1]] == stage[at[0]] + 1
    assert main(["simulate", str(EXAMPLES / "unequal_booms.toml"), "--every", "-1"]) == 2
    assert "--every must be > 0" in capsys.readouterr().err
    assert main(["simulate", str(EXAMPLES / "unequal_booms.toml"), "--every", "0.1"]) == 2   # nothing to thin
    assert "give --out DIR" in capsys.readouterr().err


def test_constant_torque_drive_with_a_damped_latch_in_si():
    sc = S.read(EXAMPLES / "constant_torque.toml")
    r = simulate_scenario(sc, shapes_at=(0.0, 2.0, 4.0))
    b = sc.booms[0]
    (lock,) = r.lockups
    # the hub guided along y: no y momentum ever (the guide takes x)
    assert np.max(np.abs(r.series["P_y"])) < 1e-9 * np.max(np.abs(r.series["P_x"]))
    # after it the damped latch takes the energy out
    post = r.stage == 1
    assert r.series["kinetic_energy"][post][-1] < 0.2 * r.series["kinetic_energy"][post][0]
    # shapes: SI node positions, the root on the hub, the tip a boom length away
    first, last = r.shapes[0], r.shapes[-1]
    assert r.t[-1] < 4.0 and len(r.shapes) == 2         # the run ends 1 s after the lock-up: no shape at 4
    assert first.t == 0.0 and last.t == pytest.approx(2.0)
    assert np.hypot(first.x[-1] - first.x[0], first.y[-1] - first.y[0]) == pytest.approx(b.length, rel=1e-9)
    assert np.hypot(last.x[-1] - last.x[0], last.y[-1] - last.y[0]) < b.length
    nd = r.columns(nondimensional=True)
    np.testing.assert_allclose(nd["w[0]"], r.series["w[0]"] / 2.0)
    np.testing.assert_allclose(nd["M_root[0]"], r.series["M_root[0]"] / 25.0)


def test_constant_torque_energy_is_the_drive_work():
    """Before lock-up (spring latch off, no damper) kinetic + strain energy = T theta, the work of
    the torque on the rotation relative to the hub (the guide's reaction does no work).  Without
    algorithmic dissipation (rho_inf = 1) the balance holds to 1e-5 after the first step, whose
    own error (the start accelerations, zero in the flexible modes) is first order in dt."""
    sc = S.read(EXAMPLES / "constant_torque.toml")
    first = []
    for dt in (2e-3, 1e-3):
        r = simulate_scenario(S.Scenario(hub=sc.hub, booms=sc.booms, end=S.End(3.0, event="all-locked"),
                                         solver=S.Solver(dt=dt, spectral_radius=1.0)))
        pre = r.stage == 0
        work = sc.booms[0].drive.torque * r.series["theta[0]"][pre]
        gap = r.series["kinetic_energy"][pre] + r.series["strain_energy"][pre] - work
        assert np.max(np.abs(gap[2:] - gap[2])) < 1e-5 * work[-1]
        assert r.series["strain_energy"][pre][-1] > 1e-3 * work[-1]          # the boom is bent
        first.append(abs(gap[2]))
    assert first[1] < 0.7 * first[0]


def test_simulate_errors_are_one_line(capsys, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text((EXAMPLES / "unequal_booms.toml").read_text().replace("tip_mass = 0.3", "tip_mass = -0.3"))
    assert main(["simulate", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "boom[1].tip_mass" in err
    assert main(["simulate", str(tmp_path / "none.toml")]) == 2
    assert "cannot read" in capsys.readouterr().err
    law = tmp_path / "law.toml"                          # a law that fails in the run, not on reading
    law.write_text((EXAMPLES / "unequal_booms.toml").read_text().replace(
        'drive = { kind = "spring", stiffness = 1.0, damping = 0.05 }', 'drive = { kind = "law", law = "sqrt(1.0 - theta)" }'))
    assert main(["simulate", str(law)]) == 2
    err = capsys.readouterr().err.splitlines()   # (pytest shows Exudyn's DeprecationWarnings too, one line each)
    assert err[-1].startswith(f"boomdeploy: error: {law}: boom[0].drive.law = 'sqrt(1.0 - theta)' failed at theta = 1")


def test_torque_into_a_stop_rests_in_it(capsys):
    code, d = simulate_json(capsys, "torque_into_stop.toml")
    stop = S.read(EXAMPLES / "torque_into_stop.toml").booms[0].drive[1]
    assert code == 0 and d["status"] == "locked"
    (x,) = d["lockups"]                       # NoLatch at the stop's angle: the arrival, recorded
    assert x["t"] == pytest.approx(2.0, abs=5e-3)            # the rigid boom's time: the boom is stiff
    th = d["outputs"]["theta[0]"]
    assert th["final"] == pytest.approx(stop.angle + 1.0 / stop.stiffness + stop.width / 2, abs=1e-6)
    assert stop.angle < th["max"] < stop.angle + 0.08 and th["t_max"] == pytest.approx(2.13, abs=0.05)


def test_four_booms_on_a_free_hub_lock_up_at_every_step():
    """examples/four_booms.toml on coarse meshes (n_el 4, to t = 0.5): the booms lock one by one at every step size: the lock-up
    location's Brent once solved a step of 1e-9 dt, whose iteration matrix (1/h^2) made Newton fail
    ("reduction of step size reached minimum step size") at 7 of 8 of these steps and n_el 8;
    the gap at h = 0 is now the start state's.  The lock-up times converge with dt (measured
    0.3028316, 0.3073237, 0.3105200, 0.3237620 at dt 5e-4 against 0.3027898, 0.3075191,
    0.3103834, 0.3238148 at 2.5e-4)."""
    base = S.read(EXAMPLES / "four_booms.toml")
    times = {}
    for dt in (2e-3, 1e-3, 5e-4, 2.5e-4):
        sc = replace(base, booms=tuple(replace(b, n_el=4) for b in base.booms),
                                 end=S.End(0.5), solver=S.Solver(dt=dt))
        r = simulate_scenario(sc)
        assert r.status.value == "locked" and len(r.lockups) == 4, (dt, r.reason)
        times[dt] = {x.boom: x.time for x in r.lockups}
    for b in range(4):
        assert times[5e-4][b] == pytest.approx(times[2.5e-4][b], abs=3e-4)


def test_shapes_are_written_with_the_units_and_what_made_them(capsys, tmp_path):
    """--shapes-at: the boom shapes at those instants into NAME_shapes.csv (t, boom, node, x, y)
    after the histories' comment lines; a nondimensional run says so in both files (they were
    alike but for the numbers), and every line ends in LF (the rows ended in CRLF)."""
    code, si = simulate_json(capsys, "tri_boom.toml", "--out", str(tmp_path / "si"), "--shapes-at", "0,0.3")
    code2, nd = simulate_json(capsys, "tri_boom.toml", "--out", str(tmp_path / "nd"), "--shapes-at", "0,0.3",
                              "--nondimensional")
    assert code == code2 == 0 and (si["units"], nd["units"]) == ("scenario", "nondimensional")
    sc = S.read(EXAMPLES / "tri_boom.toml")
    for folder, L in (("si", 1.0), ("nd", sc.scales.length)):
        raw = (tmp_path / folder / "tri_boom_shapes.csv").read_bytes()
        assert b"\r" not in raw and b"\r" not in (tmp_path / folder / "tri_boom.csv").read_bytes()
        lines = raw.decode().splitlines()
        assert ("nondimensional" in lines[0]) == (folder == "nd") and lines[1].startswith("# parameters: ")
        assert lines[2] == "t,boom,node,x,y"
        rows = np.array([[float(v) for v in x.split(",")] for x in lines[3:]])
        assert sorted(set(rows[:, 0] * (sc.scales.time if folder == "nd" else 1.0))) == pytest.approx([0.0, 0.3])
        assert len(rows) == 2 * sum(b.n_el + 1 for b in sc.booms)
        start = rows[(rows[:, 0] == 0) & (rows[:, 1] == 0)]
        b = sc.booms[0]                                            # straight along its direction at t = 0
        assert np.hypot(*(start[-1, 3:] - start[0, 3:])) == pytest.approx(b.length / L, rel=1e-12)
    assert main(["simulate", str(EXAMPLES / "tri_boom.toml"), "--shapes-at", "0.5"]) == 2
    assert "give --out DIR" in capsys.readouterr().err
    assert main(["simulate", str(EXAMPLES / "tri_boom.toml"), "--out", str(tmp_path), "--shapes-at", "9"]) == 2
    assert "shapes_at must be in [0, end.time + end.after = 3.5], got 9.0" in capsys.readouterr().err


def test_a_run_beyond_the_cost_guard_is_refused_before_it_is_built(capsys, tmp_path):
    """n_el 10^8 (it grew to 2 GB assembling) or end.time 10^6 (every step's state is kept) is
    refused with its cost, as `run` does, unless --allow-expensive / allow_expensive=True."""
    from boomdeploy.models.outputs import check_cost

    sc = S.read(EXAMPLES / "tri_boom.toml")
    huge = replace(sc, booms=(replace(sc.booms[0], n_el=10**8),) + sc.booms[1:])
    with pytest.raises(S.ParameterError, match=r"element-steps, .*x the 5e\+07 allowed without allow_expensive"):
        simulate_scenario(huge)
    with pytest.raises(S.ParameterError, match="more than Exudyn's step counter"):
        check_cost(replace(sc, end=S.End(1e7), solver=replace(sc.solver, dt=1e-3)), allow_expensive=True)
    check_cost(sc)                                                       # the file itself is cheap
    wide = replace(sc, end=S.End(1.0), solver=replace(sc.solver, dt=0.5),
                   booms=(replace(sc.booms[0], n_el=20000),) + sc.booms[1:])      # 4e4 element-steps only,
    with pytest.raises(S.ParameterError, match=r"80047 coordinates make Exudyn's dense linearisation 143 GiB"):
        check_cost(wide)                                                 # but it crashed Exudyn
    for truthy in ("no", 1, None):
        with pytest.raises(S.ParameterError, match="allow_expensive must be True or False"):
            check_cost(sc, allow_expensive=truthy)
    long_ = tmp_path / "long.toml"
    long_.write_text((EXAMPLES / "tri_boom.toml").read_text().replace("time = 3.0", "time = 1e6"))
    assert main(["simulate", str(long_)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--allow-expensive" in err
