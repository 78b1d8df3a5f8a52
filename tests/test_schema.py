"""The result schema (compare/schema.py, docs/schema.md): valid results of every built-in engine
pass it, and each way a third-party result can be wrong becomes a FAILED result that names the
engine and the field, inside compare_case and sweep, never a traceback from deep inside."""
import dataclasses
import math

import numpy as np
import pytest

from boomdeploy import Case, Deployment, Failure, Histories, PostLock, Status
from boomdeploy.compare import Adapter, compare_case, get_engine, safe_run, sweep
from boomdeploy.compare.schema import violations


def exact_rigid(case: Case, **_) -> Deployment:
    """The undamped rigid pendulum on a fixed hub, theta = (pi/2)(1 - cos tau): exact."""
    tau = np.linspace(0, math.pi / 2, 300)
    z = np.zeros_like(tau)
    return Deployment(case, "exact", Status.LOCKED, "closed form", tau_D=math.pi / 2, w_lock=0.0,
                      theta_dot_lock=math.pi / 2, v_lock=0.0,
                      histories=Histories(tau, (math.pi / 2) * (1 - np.cos(tau)), z, z))


def returns_none(case):
    return None


def nan_tau(case):
    return dataclasses.replace(exact_rigid(case), tau_D=math.nan)


def repeated_last_point(case):
    r = exact_rigid(case)
    h = r.histories
    rep = Histories(*(np.append(getattr(h, f), getattr(h, f)[-1]) for f in ("tau", "theta", "v", "w")))
    return dataclasses.replace(r, histories=rep)


def wrong_sign(case):
    """theta measured the other way: it falls to -pi/2."""
    r = exact_rigid(case)
    h = r.histories
    return dataclasses.replace(r, theta_dot_lock=-r.theta_dot_lock,
                               histories=Histories(h.tau, -h.theta, h.v, h.w))


def raises(case):
    raise RuntimeError("my solver diverged")


def missing_failure(case):
    return Deployment(case, "x", Status.FAILED, "it broke")


BROKEN = [(returns_none, "result: is None"), (nan_tau, "tau_D: must be a finite number"),
          (repeated_last_point, "histories.tau: must increase strictly"),
          (wrong_sign, "theta_dot_lock: must be > 0"), (raises, "raised RuntimeError: my solver diverged"),
          (missing_failure, "failure: a FAILED result must say why")]


@pytest.mark.parametrize("fn, message", BROKEN, ids=[f.__name__ for f, _ in BROKEN])
def test_a_broken_engine_gives_a_failed_result_naming_engine_and_field(fn, message):
    r = safe_run(Adapter("mine", fn, "1"), Case(0.1))
    assert r.status is Status.FAILED and "'mine'" in r.reason and message in r.reason
    assert r.failure in (Failure.INVALID_RESULT, Failure.EXCEPTION)
    assert violations(r, Case(0.1)) == ()              # what comes out keeps the schema itself


def test_compare_and_sweep_go_on_past_a_broken_engine():
    results, rows = compare_case(Case(0.1), [get_engine("rigid"), Adapter("mine", repeated_last_point, "1")])
    assert results[1].status is Status.FAILED and "histories.tau" in results[1].reason
    assert math.isnan(rows[0].theta_max_abs) and rows[0].status == "failed"
    res = sweep([Adapter("none", returns_none, "1"), get_engine("rigid")], [Case(0.1), Case(0.2)],
                workers=1, progress=False)
    assert [r["status"] for r in res.rows] == ["failed", "locked", "failed", "locked"]
    assert all(r["failure"] == "invalid-result" for r in res.failures)


@pytest.mark.parametrize("word", ["f4", "linear", "rigid", "exudyn:n_el=8:dtau=2e-3:estimate=false"])
@pytest.mark.parametrize("case", [Case(0.3), Case(1.0, m_R=2.0, zeta=0.05)], ids=["fixed", "free"])
def test_every_built_in_engine_keeps_the_schema(word, case):
    r = get_engine(word, post_lock_periods=1)(case)
    assert r.status is Status.LOCKED and violations(r, case) == ()


def test_the_rules_that_guard_the_lock_up_instant():
    case = Case(0.1)
    good = exact_rigid(case)
    assert violations(good, case) == ()
    fields = lambda r: {v.field for v in violations(r, case)}  # noqa: E731
    assert "histories.tau" in fields(dataclasses.replace(good, tau_D=1.5))             # history ends elsewhere
    assert "case" in fields(dataclasses.replace(good, case=Case(0.2)))
    h = good.histories
    assert "histories.v" in fields(dataclasses.replace(good, histories=Histories(h.tau, h.theta, h.v + 0.1, h.w)))
    early = h.theta.copy()
    early[100] = math.pi / 2 + 0.1
    assert "tau_D" in fields(dataclasses.replace(good, histories=Histories(h.tau, early, h.v, h.w)))
    tau = np.linspace(good.tau_D, good.tau_D + 3, 50)
    pl = PostLock(tau=tau, M_R=np.sin(tau), M_R_peak=0.5, window=3.0)
    assert "post_lock.M_R_peak" in fields(dataclasses.replace(good, post_lock=pl))   # below the sampled max
