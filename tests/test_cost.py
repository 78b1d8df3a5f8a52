"""The cost guard (boomdeploy/cost.py): one estimate per point, one budget per point and per command,
and the limits of what each engine and double precision can represent, refused by name."""
from __future__ import annotations

import math
import subprocess
import sys

import pytest

from boomdeploy import Case
from boomdeploy.case import M_T_MAX, REPRESENTABLE, TAU_MAX_MIN, ParameterError
from boomdeploy.compare.engines import ExudynEngine, ReducedEngine, check_points, get_engine
from boomdeploy.compare.engines.mujoco import MAX_HINGES, MujocoEngine
from boomdeploy.cost import COMMAND_BUDGET, POINT_BUDGET
from boomdeploy.reduced import levels
from boomdeploy.reduced.cost import estimate, fastest_frequency


@pytest.mark.parametrize("level,k", [("f4", 1e-5), ("f4", 3e-3), ("linear", 1e-4), ("f2", 0.05),
                                     ("ritz", 0.1), ("ritz", 2.0)])
def test_the_step_estimate_follows_the_solver(level, k):
    """Estimated to a lock-up at the rigid time, the steps are within a factor 2 of the solver's."""
    case = Case(k)
    run = ReducedEngine(level)(case)
    assert run.locked
    steps, _ = estimate(case, level, tau_max=100.0, lock_factor=run.tau_D / math.pi * 2)
    assert 0.5 < steps / run.info["n_steps"] < 2.0, (steps, run.info["n_steps"])


def test_the_fastest_frequency_is_eq_13s_flexural_one_on_a_fixed_hub():
    """Fixed hub: the top frequency of eq 9 is omega_2 (eq 13); omega* sqrt(3/k) as k -> 0."""
    from boomdeploy.reduced.closed_form import coupled_frequencies

    for k in (1e-4, 0.1, 1.0, 30.0):
        assert fastest_frequency(Case(k)) == pytest.approx(coupled_frequencies(Case(k))[1], rel=1e-9)


@pytest.mark.parametrize("case", [Case(1.0, 1.0, 1.0), Case(0.1, 0.0, 0.25), Case(20.0, 5.0, 3.0)])
def test_the_free_hubs_fastest_frequency_is_the_top_eigenvalue_of_eq_3(case):
    """Exact arithmetic with v eliminated equals the 3x3 generalized eigenproblem of eq 3 in floats,
    where those are well conditioned."""
    import numpy as np

    H1 = case.H1
    I_ww, I_tw, I_tv, I_vw, I_vv = ((33 / 140 + case.m_T) / H1, (11 / 40 + case.m_T) / H1, (0.5 + case.m_T) / H1,
                                    (3 / 8 + case.m_T) / H1, (1 + case.m_T + case.m_R) / H1)
    top = 0.0
    for s in (0.0, 1.0):
        M = np.array([[1.0, -I_tv * s, -I_tw], [-I_tv * s, I_vv, I_vw * s], [-I_tw, I_vw * s, I_ww]])
        top = max(top, np.max(np.linalg.eigvals(np.linalg.solve(M, np.diag([1.0, 0.0, 3.0 / case.k]))).real))
    assert fastest_frequency(case) == pytest.approx(math.sqrt(top), rel=1e-10)


def test_a_heavy_tip_makes_the_boom_stiff_in_tau_not_singular():
    """det M ~ 0.019 / m_T: the top frequency grows as sqrt(m_T) (tau runs on the tip's slow pendulum)."""
    f = [fastest_frequency(Case(1.0, m_T)) for m_T in (1e4, 1e6, 1e8)]
    assert f[1] / f[0] == pytest.approx(10, rel=1e-4) and f[2] / f[1] == pytest.approx(10, rel=1e-6)
    with pytest.raises(ParameterError, match="the f4 level cannot integrate k = 1e-05, m_T = 1e.08"):
        ReducedEngine("f4").check(Case(1e-5, 1e8))


@pytest.mark.parametrize("level", [lv.name for lv in levels.REGISTRY])
def test_a_level_refuses_only_what_it_cannot_integrate(level):
    tiny = Case(1e-13)
    engine = ReducedEngine(level)
    if levels.level(level).flexible:
        with pytest.raises(ParameterError, match=r"^the .* level cannot integrate k = 1e-13, .* max_steps"):
            engine.check(tiny)
        engine.check(Case(1e-7))            # ~5e5 steps: it runs
    else:                                   # no flexural mode: any representable k runs
        for k in (REPRESENTABLE[0], 1e-13, REPRESENTABLE[1]):
            engine.check(Case(k))


@pytest.mark.slow
def test_a_point_and_a_command_over_their_budgets_are_refused_and_allow_expensive_lifts_both():
    slow = ReducedEngine("ritz", modes=32)
    assert slow.cost(Case(1e-3)).seconds > POINT_BUDGET
    with pytest.raises(ParameterError, match="a point may take"):
        check_points([(slow, Case(1e-3))])
    assert check_points([(slow, Case(1e-3))], allow_expensive=True) > POINT_BUDGET
    cheap = ReducedEngine("f4")
    many = [(cheap, Case(1 + i * 1e-6)) for i in range(int(COMMAND_BUDGET / cheap.cost(Case(1)).seconds * 1.2))]
    with pytest.raises(ParameterError, match=r"points estimated at .* a command may take"):
        check_points(many)
    with pytest.raises(ParameterError, match="allow_expensive must be True or False"):
        check_points(many[:1], allow_expensive="no")


def test_every_engine_estimates_and_the_full_model_keeps_its_element_step_guard():
    case = Case(0.3, zeta=0.02)
    for engine in (ReducedEngine("f4"), ReducedEngine("ritz"), ExudynEngine(), MujocoEngine()):
        c = engine.cost(case)
        assert 0 < c.seconds < POINT_BUDGET and c.what
    # the full model: 5e7 element-steps (models/budget.py COST_LIMIT) is the point budget
    assert ExudynEngine(n_el=64, dtau=1e-5).cost(case).seconds > POINT_BUDGET
    with pytest.raises(ParameterError, match="element-steps"):
        ExudynEngine(n_el=64, dtau=1e-5).check(case)


@pytest.mark.parametrize("kw,name", [
    (dict(k=4e-324), "k"), (dict(k=1e-160), "k"), (dict(k=1e160), "k"), (dict(k=1, m_T=1e-200), "m_T"),
    (dict(k=1, m_T=1e200), "m_T"), (dict(k=1, m_T=2e8), "m_T"), (dict(k=1, m_R=1e-170), "m_R"), (dict(k=1, m_R=1e170), "m_R"),
    (dict(k=1, zeta=1e-310), "zeta"),
])
def test_parameters_beyond_double_precision_are_refused_by_name(kw, name):
    with pytest.raises(ParameterError, match=rf"^{name} must be .*(within|at most)"):
        Case(**kw)
    Case(**{**kw, name: 1.0 if name != "zeta" else 0.0})      # the same case in range is fine


def test_the_full_model_refuses_k_beyond_its_finest_mesh_and_the_engines_a_tau_max_below_rest():
    with pytest.raises(ParameterError, match="above what the full model answers"):
        ExudynEngine().check(Case(3000.0))
    ExudynEngine().check(Case(1000.0))
    with pytest.raises(ParameterError, match="above what the mujoco chain answers"):
        MujocoEngine().check(Case(3000.0))
    for engine in (get_engine("f4"), get_engine("ritz"), get_engine("mujoco")):
        with pytest.raises(ParameterError, match="tau_max must be >= 1e-06"):
            type(engine)(**{**{f: getattr(engine, f) for f in engine.__dataclass_fields__}, "tau_max": TAU_MAX_MIN / 3})


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "boomdeploy", *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("args,says", [
    (["run", "--model", "linear", "--k", "3e-11"], "error: the linear level cannot integrate k = 3e-11, m_T = 1, zeta = 0"),
    (["run", "--model", "f3", "--k", "5e-324"], "argument --k: k must be within"),
    (["run", "--model", "f1", "--k", "1", "--m-R", "1e-200"], "argument --m-R: m_R must be within"),
    (["run", "--model", "f4", "--k", "1", "--tau-max", "1e-9"], "argument --tau-max: tau_max must be >= 1e-06"),
    (["run", "--model", f"mujoco:n={MAX_HINGES + 1}", "--k", "1"], f"at most {MAX_HINGES}"),
    (["run", "--model", "ritz:modes=4:modes=8", "--k", "1"], "'modes' given more than once"),
    (["run", "--model", "exudyn", "--k", "5e4"], "above what the full model answers"),
    (["run", "--model", "exudyn", "--k", "1", "--n-el", "4", "--dtau", "0.5"], "argument --dtau: dtau = 0.5 takes fewer"),
    (["run", "--model", "exudyn", "--k", "1e-150", "--n-el", "4", "--dtau", "2e-3"],
     "the full model cannot represent k = 1e-150"),
    (["run", "--model", "mujoco:n=4", "--k", "1e-30"], "MuJoCo cannot model k = 1e-30"),
    (["run", "--model", "f4", "--k", "2", "--post-lock", "1e-200"], "argument --post-lock: post_lock_periods = 1e-200"),
    (["run", "--model", "f4", "--k", "1", "--k", "2"], "argument --k: given more than once"),
    (["compare", "--k", "1", "--models", "ritz:modes=3,f4,ritz:modes=03"], "are the same engine"),
    (["sweep", "--logspace", "2", "2", "4", "--out", "x.csv"], "--logspace: 2 given more than once"),
    (["run", "--model", "ritz:", "--k", "1"], "an empty engine option"),
    (["run", "--model", "f4", "--k", "3e-401"], "argument --k: '3e-401' underflows to 0"),
    (["run", "--model", "exudyn", "--k", "1", "--tol-w-lock", "5"], "argument --tol-w-lock: tol.w_lock must be at most 1"),
    (["run", "--model", "mujoco:n=4:dt=0.3", "--k", "2"], "dt = 0.3 is beyond RK4's stability"),
    (["run", "--model", "mujoco", "--k", "1e-7"], "a point may take"),
    (["sweep", "--values", "2,,3", "--out", "x.csv"], "--values: an empty item"),
    (["sweep", "--values", "0.5,0.50", "--out", "x.csv"], "--values: 0.5 given more than once"),
    (["sweep", "--models", "f4,rigid,f4", "--values", "1", "--out", "x.csv"], "--models: 'f4' given more than once"),
    (["compare", "--k", "1", "--models", "linear,,f4"], "--models: an empty item"),
    (["certify", "f4", "--cases", "x,y,x"], "--cases: 'x' given more than once"),
    (["sweep", "--models", "rigid", "--linspace", "0.5", "2", "950000", "--out", "x.csv"], "a command may take"),
    (["sweep", "--logspace", "1", "2", "100000000", "--allow-expensive", "--out", "x.csv"], "split the work"),
    (["sweep", "--models", "", "--values", "1", "--out", "x.csv"], "--models: an empty item"),
    (["sweep", "--values", "1", "--cache", "", "--out", "x.csv"], "--cache is empty"),
    (["run", "--model", "exudyn", "--k", "1", "--tau-max", "-1"], "argument --tau-max: tau_max must be > 0"),
    (["certify", "f4", "--workers", "1000000"], "argument --workers: must be at most"),
    (["reproduce", "--workers", "0"], "argument --workers: must be a whole number >= 1"),
])
@pytest.mark.slow
def test_the_cli_refuses_by_name_before_anything_runs(args, says, tmp_path):
    p = subprocess.run([sys.executable, "-m", "boomdeploy", *args], capture_output=True, text=True, timeout=120,
                       cwd=tmp_path)
    assert p.returncode == 2, p.stderr
    assert says in p.stderr and len(p.stderr.strip().splitlines()) == 1 and "Traceback" not in p.stderr, p.stderr
    assert not any(f.is_file() for f in tmp_path.rglob("*"))     # refused before the first point


CORNERS = [Case(k, m_T, m_R, zeta) for k in (1e-6, 1e150) for m_T in (0.0, REPRESENTABLE[0], M_T_MAX)
           for m_R in (math.inf, REPRESENTABLE[0]) for zeta in (0.0, 1 - 1e-12)]


@pytest.mark.parametrize("level", ["f4", "linear", "rigid"])
@pytest.mark.parametrize("post_lock", [None, 1.0])
@pytest.mark.slow
def test_the_representable_corners_are_refused_by_name_or_run_to_a_status(level, post_lock):
    """No case within the representable range breaks the schema, raises or warns: the engine's
    check refuses it by name, or it runs to locked, no-lockup or failed with a reason."""
    import warnings

    from boomdeploy.compare.engines import safe_run

    engine = ReducedEngine(level, post_lock_periods=post_lock)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for case in CORNERS:
            try:
                check_points([(engine, case)])
            except ParameterError:
                continue
            r = safe_run(engine, case)
            assert "schema" not in r.reason and "raised" not in r.reason, (case, r.reason)


def test_allow_expensive_reaches_an_exudyn_engine_of_any_word():
    """run --model exudyn:n_el=... --allow-expensive was still refused by the full model's own guard:
    only the bare word 'exudyn' was told of the flag."""
    from boomdeploy.cli.inputs import allowing

    engine = allowing(get_engine("exudyn:n_el=10000:dtau=1e-3"), True)
    assert engine.allow_expensive
    check_points([(engine, Case(1.0))], allow_expensive=True)         # not refused
    with pytest.raises(ParameterError, match="element-steps"):
        check_points([(get_engine("exudyn:n_el=10000:dtau=1e-3"), Case(1.0))], allow_expensive=True)
