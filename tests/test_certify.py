"""Certification (compare/certify.py, `boomdeploy certify`, boomdeploy.testing.check_engine) on a
small stand-in reference table made from two Exudyn resolutions (tests/standin_reference.py)."""
import math
import re
import sys
from pathlib import Path

import pytest

from boomdeploy import Case, Status
from boomdeploy.cli import main
from boomdeploy.compare import Adapter, get_engine
from boomdeploy.compare import certify as C
from boomdeploy.compare.certify_report import write_report
from boomdeploy.testing import check_engine

sys.path.insert(0, str(Path(__file__).parent))
from standin_reference import make  # noqa: E402

pytest.importorskip("mujoco")


@pytest.fixture(scope="module")
def reference():
    return (make("free-damped", Case(1.0, m_R=2.0, zeta=0.05)),
            make("fixed-damped", Case(0.3, zeta=0.02)),
            make("near-miss", Case(0.3, zeta=0.02), periods=None, fragile=True))


def nan_engine(case):
    from test_schema import exact_rigid

    import dataclasses

    return dataclasses.replace(exact_rigid(case), w_lock=math.nan)


@pytest.mark.slow
def test_mujoco_passes_against_the_exudyn_model(reference, tmp_path):
    """Agreement between models: the MuJoCo chain at N = 12 inside the Exudyn stand-in's bars."""
    cert = C.certify(get_engine("mujoco:n=12"), reference=reference[:1], workers=1, convergence=1)
    assert cert.passed, cert.summary()
    (case,) = cert.cases
    assert {c.quantity for c in case.checks} == {"tau_D", "w_lock", "theta_dot_lock", "v_lock", "M_R_peak"}
    assert all(abs(c.error) <= c.allowed for c in case.checks) and case.seconds > 0
    (conv,) = cert.convergence
    assert conv.changes["tau_D"] < 1e-3 and '"n": 24' in conv.refined      # its own N -> 2N change
    report = write_report(cert, tmp_path / "rep", plots=True)
    text = report.read_text()
    assert "PASSED" in text and "mujoco" in text and "+mujoco" in text          # engine name and version
    assert (tmp_path / "rep" / "report.html").read_text().count("<table>") >= 3
    assert (tmp_path / "rep" / "figures" / "free-damped.png").stat().st_size > 1000
    assert "free-damped" in (tmp_path / "rep" / "errors.csv").read_text()


def test_a_reduced_level_fails_where_the_boom_is_flexible_and_says_where(reference):
    cert = C.certify(get_engine("rigid"), reference=reference, workers=1)
    assert not cert.passed
    bad = {c.name: c for c in cert.failures}
    assert "w_lock" in " ".join(bad["fixed-damped"].problems)      # a rigid boom has no tip deflection
    frame = cert.to_frame()
    assert list(frame.index) == [r.name for r in reference] and bool(frame.loc["near-miss", "fragile"])
    near = next(c for c in cert.cases if c.name == "near-miss")
    fixed = next(c for c in cert.cases if c.name == "fixed-damped")
    tau = lambda c: next(ch for ch in c.checks if ch.quantity == "tau_D")  # noqa: E731
    assert tau(near).allowed == pytest.approx(C.FRAGILE_FACTOR * tau(fixed).allowed)   # same case, marked fragile
    assert not any(ch.quantity == "M_R_peak" for ch in near.checks)   # the reference has no post-lock window there


def test_a_broken_engine_gets_a_report_naming_what_is_wrong(reference, tmp_path):
    with pytest.raises(AssertionError) as err:
        check_engine(Adapter("broken", nan_engine, "0"), reference=reference[1:2], out=tmp_path / "b")
    assert "fixed-damped" in str(err.value) and "w_lock: must be a finite number" in str(err.value)
    text = (tmp_path / "b" / "report.md").read_text()
    assert "FAIL" in text and "engine 'broken' broke the result schema" in text


def test_the_cli_exit_status_is_the_verdict(reference, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(C, "load_reference", lambda: reference)
    assert main(["certify", "mujoco:n=12", "--out", str(tmp_path / "ok"), "--cases", "free-damped",
                 "--workers", "1", "--convergence", "0", "--no-progress"]) == 6      # one case of three: partial
    out = capsys.readouterr().out
    assert "PARTIAL certification, 1/1 reference cases pass (a partial run: 1 of the table's 3)" in out
    assert "PASSED" not in out and "PARTIAL" in (tmp_path / "ok" / "report.md").read_text()
    assert main(["certify", "rigid", "--out", str(tmp_path / "sub"), "--cases", "fixed-damped", "--workers", "1",
                 "--no-plots", "--no-progress"]) == 5                         # a subset that fails: FAILED
    assert main(["certify", "rigid", "--out", str(tmp_path / "no"), "--workers", "1", "--no-plots",
                 "--no-progress"]) == 5
    assert (tmp_path / "no" / "report.html").exists()
    assert main(["certify", "rigid", "--cases", "nope", "--no-progress"]) == 2
    assert "unknown reference case" in capsys.readouterr().err


def test_a_case_the_engine_does_not_lock_up_on_fails_on_its_status(reference):
    from boomdeploy.compare.engines import MujocoEngine

    cert = C.certify(MujocoEngine(n=6, tau_max=1.0), reference=reference[:1], workers=1, convergence=0)
    (case,) = cert.cases
    assert case.status is Status.NO_LOCKUP and "status no-lockup, the reference is locked" in case.problems[0]


@pytest.mark.slow
def test_a_reduced_level_on_the_project_reference_table(tmp_path):
    """The memo's f4 level on every case of the shipped table (cheap): below the threshold, damped,
    it is within the rule in tau_D; where the boom bends far (k >= 10) it is not."""
    from boomdeploy.compare.reference import load

    try:
        table = load()
    except FileNotFoundError:
        pytest.skip("the reference table's data (compare/reference.json) is not in this checkout")
    cert = C.certify(get_engine("f4"), reference=table, workers=1)
    assert len(cert.cases) == len(table) and not cert.convergence            # f4 has no discretisation
    by = {c.name: c for c in cert.cases}
    tau = lambda name: next(ch for ch in by[name].checks if ch.quantity == "tau_D")  # noqa: E731
    assert tau("fixed-mT1-k0.05-z0.02").passed
    assert not tau("fixed-mT1-k30-z0.02").passed
    assert {c.name for c in cert.cases if c.fragile} == {r.name for r in table if r.fragile}
    text = write_report(cert, tmp_path / "f4").read_text()
    assert all((f"| {r.name} * |" in text) == r.fragile for r in table)     # fragile rows marked
    # every table renders: each row has its header's cells (a | inside a cell is escaped)
    block = []
    for line in text.splitlines() + [""]:
        if line.startswith("|"):
            block.append(len(re.findall(r"(?<!\\)\|", line)))
        elif block:
            assert len(set(block)) == 1, block
            block = []
    assert "max \\|theta - theta_ref\\|" in text and " %" in text     # the share of the allowance used


@pytest.mark.slow
def test_the_project_table_judges_what_the_reference_can_give():
    """Two cheap rows of the project's reference table on the default MuJoCo engine: an undamped
    case's theta_dot_lock is not judged (the reference cannot give it converged), and the fragile
    free-hub case passes by crossing at the reference's near miss, judged with the plain allowance."""
    cert = C.certify(get_engine("mujoco"), cases=["fixed-mT1-k3-z0", "free-mR2-mT0.5-k0.5-z0"], workers=2,
                     convergence=0)
    undamped, fragile = cert.cases
    rate = next(ch for ch in undamped.checks if ch.quantity == "theta_dot_lock")
    assert rate.passed is None and "not judged" in rate.note and undamped.passed, undamped.problems
    assert fragile.passed and "near miss" in fragile.passage, fragile.problems
    tau = next(ch for ch in fragile.checks if ch.quantity == "tau_D")
    assert abs(tau.error) <= tau.allowed == pytest.approx(C.TOLERANCES["tau_D"].allowed(tau.reference, tau.bar))
    assert tau.reference < cert.references[1].tau_D - 0.1          # the near miss, 0.18 before the crossing


@pytest.mark.slow
def test_a_part_of_the_table_is_partial_never_a_certificate(reference):
    """A subset that passes is PARTIAL with n of the table's N (not PASSED, not certified); a subset
    that fails is FAILED.  check_engine returns a partial run's certificate (the caller asked for
    a part) and raises only on a failing case."""
    from boomdeploy.testing import check_engine

    chain = get_engine("mujoco:n=12")
    part = C.certify(chain, reference=reference, cases=["free-damped"], workers=1, convergence=0)
    assert part.outcome is C.Outcome.PARTIAL and not part.passed and not part.complete, part.summary()
    assert "PARTIAL certification, 1/1 reference cases pass (a partial run: 1 of the table's 3)" in part.summary()
    whole = C.certify(chain, reference=reference[:1], workers=1, convergence=0)   # a table of that one case
    assert whole.outcome is C.Outcome.PASSED and whole.passed and whole.complete, whole.summary()
    failing = C.certify(get_engine("rigid"), reference=reference, cases=["fixed-damped"], workers=1, convergence=0)
    assert failing.outcome is C.Outcome.FAILED and not failing.passed
    assert check_engine(chain, reference=reference, cases=["free-damped"]).outcome is C.Outcome.PARTIAL
    with pytest.raises(AssertionError, match="FAILED certification, 0/1"):
        check_engine("rigid", reference=reference, cases=["fixed-damped"])
