"""compare/: matched histories, error metrics, sweeps with cache, failures, pool and Dask."""
import math
import re
from pathlib import Path

import numpy as np
import pytest

from boomdeploy import Case, Deployment, Histories, ParameterError, Status
from boomdeploy.compare import Adapter, compare_case, get_engine, pair_errors, resample, sweep, write_table
from boomdeploy.compare.cache import Cache, CacheWarning
from boomdeploy.compare.records import EngineId, SweepRecord
from boomdeploy.compare.sweep import Point, record, row
from boomdeploy.result import Failure

ROOT = Path(__file__).resolve().parents[1]


def test_an_engine_against_itself_has_zero_error():
    r = get_engine("f4", post_lock_periods=1)(Case(0.3, m_R=2.0))
    row = pair_errors(r, r)
    for key in ("theta_max_abs", "theta_rms", "v_max_abs", "w_max_abs", "d_tau_D", "d_w_lock", "d_M_R_peak"):
        assert getattr(row, key) == 0.0, key


def test_resampling_is_exact_on_cubics_and_converges_on_smooth_signals():
    tau = np.linspace(0, 2, 41)
    cubic = lambda t: 1 - 2 * t + 0.5 * t**2 - 0.3 * t**3  # noqa: E731
    h = Histories(tau=tau, theta=cubic(tau), v=2 * cubic(tau), w=-cubic(tau))
    fine = np.linspace(0, 2, 777)
    r = resample(h, fine)
    assert np.max(np.abs(r["theta"] - cubic(fine))) < 1e-13 and np.max(np.abs(r["v"] - 2 * cubic(fine))) < 1e-13
    errs = []
    for n in (41, 81, 161):
        t = np.linspace(0, 2, n)
        r = resample(Histories(t, np.sin(3 * t), t, t), fine)
        errs.append(np.max(np.abs(r["theta"] - np.sin(3 * fine))))
    assert errs[1] < errs[0] / 10 and errs[2] < errs[1] / 10      # fourth order
    with pytest.raises(ValueError):
        resample(h, np.linspace(0, 3, 5))


def test_compare_case_matches_up_to_the_earlier_lock_up():
    case = Case(0.1)
    (ref, lin), rows = compare_case(case, [get_engine("f4"), get_engine("linear")])
    row = rows[0]
    assert row.tau_end == pytest.approx(min(ref.tau_D, lin.tau_D))
    assert row.d_tau_D == pytest.approx(lin.tau_D - ref.tau_D)
    assert 0 < row.theta_rms <= row.theta_max_abs


def test_engine_words():
    assert get_engine("exudyn:n_el=32:dtau=5e-4").key == get_engine("exudyn:dtau=5e-4:n_el=32").key
    for bad, name in (("f9", "model"), ("exudyn:foo=1", "foo"), ("f4:n_el=3", "f4"), ("exudyn:n_el", "name=value")):
        with pytest.raises(ParameterError, match=name):
            get_engine(bad)


def exact_rigid(case: Case) -> Deployment:
    tau = np.linspace(0, math.pi / 2, 300)
    z = np.zeros_like(tau)
    return Deployment(case, "exact", Status.LOCKED, "closed form", tau_D=math.pi / 2, w_lock=0.0,
                      theta_dot_lock=math.pi / 2, v_lock=0.0,
                      histories=Histories(tau, (math.pi / 2) * (1 - np.cos(tau)), z, z))


CALLS = {"n": 0}


def interrupting(case: Case) -> Deployment:
    CALLS["n"] += 1
    if CALLS["n"] == 4:
        raise KeyboardInterrupt
    return exact_rigid(case)


def broken(case: Case) -> Deployment:
    if case.k > 0.5:
        raise RuntimeError("the toy code diverged")
    return exact_rigid(case)


def test_interrupted_sweep_resumes_without_recomputing(tmp_path):
    cases = [Case(k) for k in (0.1, 0.2, 0.3, 0.4, 0.5, 0.6)]
    CALLS["n"] = 0
    with pytest.raises(KeyboardInterrupt):
        sweep([Adapter("toy", interrupting, "1")], cases, cache_dir=tmp_path, workers=1, progress=False, chunk=1)
    assert len(list(tmp_path.glob("*.json"))) == 3            # what finished was kept, whole
    assert not list(tmp_path.glob(".*tmp"))
    again = sweep([Adapter("toy", exact_rigid, "1")], cases, cache_dir=tmp_path, workers=1, progress=False)
    assert again.computed == 3 and len(again.rows) == 6
    third = sweep([Adapter("toy", exact_rigid, "1")], cases, cache_dir=tmp_path, workers=1, progress=False)
    assert third.computed == 0 and third.rows == again.rows
    newer = sweep([Adapter("toy", exact_rigid, "2")], cases, cache_dir=tmp_path, workers=1, progress=False)
    assert newer.computed == 6                                 # a new version is a new key


def test_transient_failures_are_not_cached(tmp_path):
    """An exception (or a wall-clock limit) may not happen next time: reported, not cached."""
    cases = [Case(k) for k in (0.2, 0.7)]
    first = sweep([Adapter("toy", broken, "1")], cases, cache_dir=tmp_path, workers=1, progress=False)
    assert len(first.failures) == 1 and len(list(tmp_path.glob("*.json"))) == 1
    again = sweep([Adapter("toy", broken, "1")], cases, cache_dir=tmp_path, workers=1, progress=False)
    assert again.computed == 1


def test_files_are_readable_by_others_and_carry_the_source_hash(tmp_path):
    import os
    import stat

    from boomdeploy.provenance import stamp

    f = write_table(tmp_path / "t.csv", [{"a": 1.0}], {})
    assert stat.S_IMODE(os.stat(f).st_mode) == 0o666 & ~_umask()
    assert stamp()["source"] in f.read_text() and len(stamp()["source"]) == 12
    assert stamp()["source"] in get_engine("f4").key and stamp()["source"] in get_engine("exudyn").key


def _umask():
    import os

    m = os.umask(0)
    os.umask(m)
    return m


def test_failures_are_recorded_and_the_sweep_goes_on():
    res = sweep([Adapter("toy", broken, "1"), get_engine("f1")], [Case(k) for k in (0.2, 0.7, 1.0)],
                workers=1, progress=False)
    assert len(res.records) == len(res.rows) == 6
    fails = {(r.engine.name, r.case.k): r.reason for r in res.failed}
    assert res.failures == [r.row() for r in res.failed]
    assert fails[("toy", 0.7)] == "engine 'toy' raised RuntimeError: the toy code diverged"
    assert "blow-up" in fails[("f1", 1.0)]
    assert {r.engine.name: r.failure for r in res.failed} == {"toy": Failure.EXCEPTION, "f1": Failure.BLOW_UP}
    assert all(r.status is Status.LOCKED for r in res.records if r.engine.name == "toy" and r.case.k == 0.2)


def sweep_numbers(res):
    return [(r.engine.name, r.case.k, r.status, *(None if math.isnan(x) else x for x in (r.tau_D, r.w_lock)))
            for r in res.records]


def test_pool_gives_the_serial_numbers():
    engines = [get_engine("f4"), get_engine("f2")]
    cases = [Case(k) for k in np.geomspace(0.05, 5, 12)]
    serial = sweep(engines, cases, workers=1, progress=False)
    pool = sweep(engines, cases, workers=2, progress=False, chunk=3)
    assert sweep_numbers(pool) == sweep_numbers(serial)


@pytest.mark.slow
def test_dask_local_cluster_gives_the_pool_numbers():
    distributed = pytest.importorskip("distributed")
    engines = [get_engine("f4"), Adapter("toy", exact_rigid, "1")]
    cases = [Case(k) for k in (0.1, 0.5, 2.0)]
    pool = sweep(engines, cases, workers=2, progress=False, chunk=1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        dask = sweep(engines, cases, scheduler=cl.scheduler_address, progress=False, chunk=1)
    assert sweep_numbers(dask) == sweep_numbers(pool)


def test_tables_carry_the_case_and_versions(tmp_path):
    _, rows = compare_case(Case(0.2), [get_engine("f4"), get_engine("f3")])
    meta = {"case": Case(0.2).as_dict()}
    csv = write_table(tmp_path / "t.csv", rows, meta).read_text()
    md = write_table(tmp_path / "t.md", rows, meta).read_text()
    for text in (csv, md):
        assert '"k": 0.2' in text and '"boomdeploy": "0.1.0"' in text and '"numpy"' in text
    assert csv.splitlines()[2].startswith("model,against")
    with pytest.raises(ValueError):
        write_table(tmp_path / "t.txt", rows, meta)


def test_point_keys_are_stable_and_distinct():
    a = Point(get_engine("f4"), Case(1.0))
    assert a.key == Point(get_engine("f4"), Case(1.0)).key
    assert a.key != Point(get_engine("f4"), Case(1.0, zeta=0.01)).key != Point(get_engine("f3"), Case(1.0)).key


# ------------------------------------------------------------------------------ typed sweep records

RECORDED = {"f4, post-lock": (get_engine("f4", post_lock_periods=1), Case(0.3)),
            "ritz": (get_engine("ritz:modes=2"), Case(0.5, zeta=0.02)),
            "f1 blow-up": (get_engine("f1"), Case(1.0)),
            "toy exception": (Adapter("toy", broken, "1"), Case(0.7))}


@pytest.mark.parametrize("name", RECORDED)
def test_a_record_is_its_row_and_back(name):
    """The row of a record makes the same record and the same row again (the cache and the CSV
    read and write rows: nothing is lost between them and the records), and the record's fields
    are the engine's answers, typed."""
    engine, case = RECORDED[name]
    rec = record(Point(engine, case))
    r = rec.row()
    assert r == row(Point(engine, case)) or rec.failure is Failure.EXCEPTION    # an exception has no stable text
    again = SweepRecord.from_row(r, rec.engine)
    assert again.row() == r and again == rec
    assert list(r)[:8] == ["k", "m_T", "m_R", "zeta", "model", "engine_version", "engine_key", "status"]
    assert list(r)[-2:] == ["M_R_peak_err", "warning_kinds"]
    assert rec.case == case and rec.engine.name == engine.name and rec.engine.key == engine.key
    d = engine(case) if rec.failure is not Failure.EXCEPTION else None
    if d is not None and rec.locked:
        assert (rec.tau_D, rec.w_lock) == (d.tau_D, d.w_lock) and rec.concerns == {w.kind for w in d.warnings}
    else:
        assert math.isnan(rec.value("tau_D")) and rec.status is Status.FAILED and rec.failure is not None


def stepped(case: Case, steps: int = 1) -> Deployment:
    return exact_rigid(case)


def test_a_record_carries_its_engines_options():
    """An Exudyn record's discretisation is read from its engine's options (no key parsing)."""
    ex = get_engine("exudyn:n_el=4:dtau=2e-3")
    assert EngineId.of(ex).options["n_el"] == 4 and EngineId.of(ex).options["dtau"] == 2e-3
    assert EngineId.of(Adapter("toy", stepped, "1", options={"steps": 3})).options == {"steps": 3,
                                                                                       "post_lock_periods": None}
    assert EngineId.of(get_engine("ritz:modes=4")).options["modes"] == 4


def test_the_cache_stores_records_as_rows_and_heals_a_row_that_makes_none(tmp_path):
    engine, case = RECORDED["f4, post-lock"]
    rec = record(Point(engine, case))
    cache = Cache.open(tmp_path)
    cache.store("a", rec)
    assert cache.load("a", engine.key, case) == rec.row() and cache.record("a", rec.engine, case) == rec
    import json

    entry = json.loads(cache.path("a").read_text())
    assert entry["format"] == 1 and entry["row"] == rec.row()
    for why, bad in {"is not a valid Concern": {**rec.row(), "warnings": [{"kind": "no such concern"}]},
                     "makes no sweep record": {k: v for k, v in rec.row().items() if k != "info"}}.items():
        cache.path("b").write_text(json.dumps({"format": 1, "sha256": _sha(bad), "row": bad}))
        with pytest.warns(CacheWarning, match=why):
            assert cache.record("b", rec.engine, case) is None
    failed = record(Point(*RECORDED["toy exception"]))
    cache.store("c", failed)                                  # transient: not cached
    assert not cache.path("c").exists() and failed.failure.transient


def _sha(row):
    import hashlib
    import json

    return hashlib.sha256(json.dumps(row, sort_keys=True).encode()).hexdigest()
