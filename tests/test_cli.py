"""The CLI contract: JSON fields, readable table, one-line errors naming the parameter, exit codes."""
import json
import subprocess
import sys

import pytest

from boomdeploy import Case
from boomdeploy.cli import main
from boomdeploy.reduced import deploy


def run(*args):
    p = subprocess.run([sys.executable, "-m", "boomdeploy", *args], capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def test_json_carries_the_result_parameters_and_versions():
    code, out, err = run("run", "--model", "f4", "--k", "1", "--m-T", "1", "--m-R", "inf", "--json",
                         "--post-lock", "1")
    assert code == 0, err
    d = json.loads(out)
    ref = deploy(Case(1.0), "f4", post_lock_periods=1)
    assert d["status"] == "locked" and d["tau_D"] == ref.tau_D and d["w_lock"] == ref.w_lock
    assert d["theta_dot_lock"] == ref.theta_dot_lock and d["M_R_peak"] == ref.post_lock.M_R_peak
    assert d["case"] == {"k": 1.0, "m_T": 1.0, "m_R": "inf", "zeta": 0.0}
    assert d["provenance"]["boomdeploy"] and d["provenance"]["numpy"]


def test_failed_level_reports_its_status_not_nan(capsys):
    assert main(["run", "--model", "f1", "--k", "1", "--json"]) == 4       # failed: exit status 4
    d = json.loads(capsys.readouterr().out)
    assert d["status"] == "failed" and d["tau_D"] is None and "blow-up" in d["reason"]


def test_table_is_readable(capsys):
    assert main(["run", "--model", "rigid", "--k", "0.5", "--zeta", "0.02"]) == 0
    out = capsys.readouterr().out
    assert "tau_D" in out and "locked" in out and "1.591115915" in out


@pytest.mark.parametrize("args,flag", [
    (["--k", "-1"], "--k"), (["--k", "1", "--m-T", "nan"], "--m-T"), (["--model", "bogus", "--k", "1"], "--model"),
    (["--k", "1", "--zeta", "1.5"], "--zeta"), (["--k", "1", "--m-R", "-3"], "--m-R"), (["--k", "abc"], "--k"),
    (["--k", "1", "--post-lock", "0"], "--post-lock"), (["--k", "1", "--wrong", "2"], "--wrong"),
])
def test_bad_input_is_one_line_naming_the_parameter(args, flag, capsys):
    with pytest.raises(SystemExit) as e:
        code = main(["run", *args])
        raise SystemExit(code)
    assert e.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and flag in err and "Traceback" not in err


def test_compare_prints_the_error_table(tmp_path, capsys):
    out = tmp_path / "errors.csv"
    assert main(["compare", "--k", "0.1", "--models", "f4,linear,rigid", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "| linear | f4 | locked" in text and "| rigid | f4 |" in text
    assert out.read_text().count("\n") >= 4


def test_sweep_writes_csv_and_failures_and_resumes(tmp_path, capsys):
    args = ["sweep", "--models", "f4,f1", "--logspace", "0.05", "2", "5", "--out", str(tmp_path / "s.csv"),
            "--cache", str(tmp_path / "cache"), "--workers", "1", "-q"]
    assert main(args) == 0
    assert "10 points (10 computed, 0 from the cache)" in capsys.readouterr().out
    assert main(args) == 0
    assert "10 points (0 computed, 10 from the cache)" in capsys.readouterr().out
    rows = (tmp_path / "s.csv").read_text().splitlines()
    assert rows[0].startswith("# sweep:") and len([r for r in rows if not r.startswith("#")]) == 11
    fails = (tmp_path / "s.failures.csv").read_text()
    assert "f1," in fails and "blow-up" in fails


@pytest.mark.parametrize("args,flag", [
    (["sweep", "--values", "1,2", "--param", "m_T"], "--k"),
    (["sweep", "--logspace", "-1", "2", "3"], "--logspace"),
    (["sweep", "--values", "1", "--models", "f4,nope"], "nope"),
    (["sweep", "--values", "1", "--workers", "0", "--no-cache"], "workers"),
    (["compare", "--k", "1", "--models", "f4"], "--models"),
    (["sweep", "--values", "1,abc"], "--values"),
    (["sweep", "--linspace", "0.1", "1", "x"], "whole number"),
    (["sweep", "--values", "1", "--out", "a.txt"], "--out"),
    (["compare", "--k", "1", "--models", "f4,linear", "--out", "x.txt"], "--out"),
    (["run", "--k", "1", "--post-lock", "1e6"], "--post-lock"),
    (["sweep", "--param", "n_el", "--values", "2.7", "--models", "exudyn", "--k", "1"], "whole numbers"),
])
def test_sweep_and_compare_bad_input(args, flag, capsys):
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and flag in err


# ------------------------------------------------------------------ what the CLI imports
# Checked in a fresh interpreter through sys.modules, not timed: bench/bench_cli_start.py prints
# the start times.
HEAVY = ("numba", "scipy", "sympy", "exudyn", "matplotlib", "numpy")


def modules_after(*args) -> set[str]:
    """The top-level and scipy modules loaded by ``boomdeploy ARGS`` in a new interpreter."""
    code = ("import sys\nfrom boomdeploy.cli import main\n"
            f"try:\n    main({list(args)!r})\nexcept SystemExit:\n    pass\n"
            "print(' '.join(sorted(sys.modules)), file=sys.stderr)")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    return set(p.stderr.strip().splitlines()[-1].split())


@pytest.mark.parametrize("args", [["--help"], ["run", "--help"], ["run", "--k", "-1"],
                                  ["run", "--model", "bogus", "--k", "1"], ["sweep", "--values", "1", "--param", "m_T"],
                                  ["reproduce", "--workers", "0"]], ids=" ".join)
def test_help_and_argument_errors_import_no_numerics(args):
    loaded = modules_after(*args)
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


@pytest.mark.slow
def test_run_f4_imports_only_what_it_uses():
    loaded = modules_after("run", "--model", "f4", "--k", "1")
    assert "numba" in loaded and "scipy.integrate" in loaded          # the compiled DOP853 and its tables
    for unused in ("scipy.interpolate", "matplotlib", "exudyn", "sympy", "tqdm", "dask"):
        assert unused not in loaded, unused


def test_level_names_agree_with_the_generated_module():
    from boomdeploy.reduced import _generated, levels

    assert (levels.DERIVED, levels.PRINTED) == (_generated.LEVELS, _generated.PRINTED)
