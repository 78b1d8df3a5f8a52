"""What a hostile but fair user tries (docs/reliability.md holds the table, row by row a test here).

Real signals to real processes: each command runs as its own process group, as under a terminal,
and gets SIGINT (Ctrl-C), SIGTERM or SIGKILL; the cache is corrupted by hand; paths are made
unwritable; discretisations are extreme.  Meshes are tiny and time steps short so that each test
costs seconds.
"""
import csv
import errno
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from boomdeploy import Case, Deployment, ParameterError, Status
from boomdeploy.compare.engines import ReducedEngine
from boomdeploy.cli import EXIT, main
from boomdeploy.compare import Adapter, ExudynEngine, get_engine, sweep
from boomdeploy.compare.cache import Cache, CacheWarning, _digest
from boomdeploy.compare.files import atomic_write
from boomdeploy.compare.sweep import Point
from boomdeploy.models import deploy
from boomdeploy.result import Failure

ROOT = Path(__file__).resolve().parents[1]
SLOW_POINT = "exudyn:n_el=8:dtau=2e-5"      # ~5 s a point: a signal lands inside Exudyn's solve
POOL_POINTS = "exudyn:n_el=8:dtau=5e-5"     # ~2 s a point
QUICK_POINTS = "exudyn:n_el=4:dtau=2e-4"    # ~0.2 s a point


def start(*args, cwd=None):
    """``python -m boomdeploy ARGS`` in its own session (its own process group, as under a shell)."""
    return subprocess.Popen([sys.executable, "-m", "boomdeploy", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True, cwd=cwd)


def group(p) -> list[int]:
    """Live processes of p's session (p and its pool workers), zombies left out."""
    out = []
    for d in Path("/proc").iterdir():
        try:
            fields = (d / "stat").read_text().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue
        if fields[3] == str(p.pid) and fields[0] != "Z":      # session id, state
            out.append(int(d.name))
    return out


def wait_for(cond, timeout=60.0, what="condition"):
    t0 = time.monotonic()
    while not cond():
        if time.monotonic() - t0 > timeout:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.05)


def in_exudyn(p) -> bool:
    """Exudyn's library is loaded by p (the model is being built or solved)."""
    return in_exudyn_pid(p.pid)


def in_exudyn_pid(pid: int) -> bool:
    try:
        return "exudynCPP" in Path(f"/proc/{pid}/maps").read_text()
    except OSError:
        return False


def interrupt(p, times=1):
    """Ctrl-C: SIGINT to the whole process group; returns (exit status, seconds to exit, stderr)."""
    t0 = time.monotonic()
    for _ in range(times):
        os.killpg(p.pid, signal.SIGINT)
        time.sleep(0.05)
    try:
        _, err = p.communicate(timeout=30)
    finally:
        cleanup(p)
    return p.returncode, time.monotonic() - t0, err


def cleanup(p):
    """End what is left of a process group this test started (by its id)."""
    if p.poll() is None:
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()


def cached_rows(folder: Path) -> list[dict]:
    return [json.loads(f.read_text())["row"] for f in folder.glob("*.json")]


# --------------------------------------------------------------------------- 1. interrupts

@pytest.mark.parametrize("command", [
    ["run", "--model", "exudyn", "--n-el", "8", "--dtau", "2e-5", "--k", "1"],
    ["compare", "--models", f"f4,{SLOW_POINT}", "--k", "1"],
    ["sweep", "--models", SLOW_POINT, "--values", "1", "--post-lock", "5", "--no-progress"],
], ids=["run", "compare", "sweep-one-point"])
@pytest.mark.slow
def test_ctrl_c_in_process_is_an_interrupt_not_a_failure(command, tmp_path):
    extra = ["--cache", str(tmp_path / "c"), "--out", str(tmp_path / "p.csv")] if command[0] == "sweep" else []
    p = start(*command, *extra)
    try:
        wait_for(lambda: in_exudyn(p), what="Exudyn loaded")
        time.sleep(1.5)                                   # model built, solve under way
        assert p.poll() is None
    finally:
        code, seconds, err = interrupt(p)
    assert code == 130 and seconds < 2.0, (code, seconds, err)
    assert "interrupted" in err and "Traceback" not in err and "failed" not in err
    assert not list(tmp_path.glob("c/*.json"))           # no point recorded


@pytest.mark.slow
def test_ctrl_c_on_a_pool_sweep_ends_at_once_and_keeps_the_finished_points(tmp_path):
    cache = tmp_path / "c"
    p = start("sweep", "--models", POOL_POINTS, "--logspace", "0.5", "5", "8", "--workers", "2",
              "--cache", str(cache), "--out", str(tmp_path / "p.csv"), "--no-progress")
    try:
        wait_for(lambda: list(cache.glob("*.json")), what="a finished point")
    finally:
        code, seconds, err = interrupt(p)
    assert code == 130 and seconds < 2.0, (code, seconds, err)
    assert f"finished points are in the cache {cache}" in err
    rows = cached_rows(cache)
    assert 1 <= len(rows) < 8 and all(r["status"] == "locked" for r in rows)
    assert not (tmp_path / "p.csv").exists()
    wait_for(lambda: not group(p), timeout=5, what="the workers to end")


def test_ctrl_c_on_a_pool_certification_ends_at_once_and_says_no_report(tmp_path):
    """certify on 2 workers: Ctrl-C ends the running cases too (it waited for them: 10 s for a
    slow engine), and the message says that no report was written."""
    p = start("certify", POOL_POINTS, "--cases", "fixed-mT1-k0.1-z0.02,fixed-mT1-k1-z0.02,fixed-mT1-k0.3-z0.02",
              "--workers", "2", "--out", str(tmp_path / "rep"), "-q")
    try:
        wait_for(lambda: len(group(p)) >= 3, what="the pool's workers")
        wait_for(lambda: all(in_exudyn_pid(w) for w in group(p) if w != p.pid), what="the workers' solves")
        time.sleep(0.5)
    finally:
        code, seconds, err = interrupt(p)
    assert code == 130 and seconds < 2.0, (code, seconds, err)
    assert "interrupted: no report was written" in err and "Traceback" not in err
    assert not (tmp_path / "rep" / "report.md").exists()
    wait_for(lambda: not group(p), timeout=5, what="the workers to end")


@pytest.mark.slow
def test_ctrl_c_ends_a_compiled_reduced_solve_at_once():
    """`run --model ritz` with many modes spends its time in numba's compiled loop, which never
    returns to Python: a KeyboardInterrupt waited for the solve's end (a new user's --modes 100 ran
    on after two Ctrl-C), then SIGINT's default action ended it without a word.  The solve runs in
    a thread (nogil) and the main thread hears the Ctrl-C: status 130 and the one line."""
    p = start("run", "--model", "ritz", "--modes", "32", "--k", "1", "--json")
    time.sleep(3.0)
    code, seconds, err = interrupt(p)
    assert code == 130 and seconds < 2.0, (code, seconds, err)
    assert err == "boomdeploy: interrupted\n", err


@pytest.mark.slow
def test_a_second_ctrl_c_ends_at_once(tmp_path):
    p = start("sweep", "--models", SLOW_POINT, "--logspace", "0.5", "5", "4", "--workers", "2",
              "--cache", str(tmp_path / "c"), "--out", str(tmp_path / "p.csv"), "--no-progress")
    try:
        wait_for(lambda: len(group(p)) >= 3 and in_exudyn(p), what="the pool")
        time.sleep(1.0)
    finally:
        code, seconds, err = interrupt(p, times=2)
    assert code in (130, -signal.SIGINT) and seconds < 2.0, (code, seconds, err)
    wait_for(lambda: not group(p), timeout=5, what="the workers to end")


@pytest.mark.slow
def test_ctrl_c_in_reproduce_keeps_the_cache_clean(tmp_path):
    cache = tmp_path / "o" / "cache"
    p = start("reproduce", "--quick", "--workers", "1", "--no-progress", "--out", str(tmp_path / "o"))
    try:
        wait_for(lambda: len(list(cache.glob("*.json"))) >= 60, timeout=120, what="60 cached points")
    finally:
        code, seconds, err = interrupt(p)
    assert code == 130 and seconds < 2.0, (code, seconds, err)
    assert "Traceback" not in err
    rows = cached_rows(cache)
    assert len(rows) >= 60 and not [r for r in rows if "KeyboardInterrupt" in r["reason"]]


def test_an_interrupt_in_an_engine_propagates_through_the_sweep(tmp_path):
    """In-process, the API: KeyboardInterrupt is never turned into a failed row."""
    def interrupted(case):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        sweep([Adapter("toy", interrupted, "1")], [Case(1.0)], cache_dir=tmp_path, workers=1,
              progress=False)
    assert not list(tmp_path.glob("*.json"))


# ---------------------------------------------------------------------- 2. a cache that heals

def _first_sweep(tmp_path):
    engines, cases = [get_engine("f4")], [Case(k) for k in (0.1, 0.5, 2.0)]
    clean = sweep(engines, cases, cache_dir=tmp_path, workers=1, progress=False)
    return engines, cases, clean


def _entry(path: Path) -> dict:
    return json.loads(path.read_text())


def _resealed(path: Path, **changes) -> str:
    """The entry with its row changed and its checksum made to match again (only the schema can tell)."""
    e = _entry(path)
    e["row"].update(changes)
    e["sha256"] = _digest(e["row"])
    return json.dumps(e)


CORRUPTIONS = {
    "empty": lambda f: "",
    "truncated": lambda f: f.read_text()[: len(f.read_text()) // 2],
    "garbage": lambda f: "\x00\x17 not json at all",
    "empty-object": lambda f: "{}",
    "null": lambda f: "null",
    "bare-row": lambda f: json.dumps(_entry(f)["row"]),              # the old format: no checksum
    "edited-number": lambda f: re.sub(r'("tau_D": )(\d)', lambda m: m[1] + str((int(m[2]) + 1) % 10),
                                      f.read_text(), count=1),
    "unknown-status": lambda f: _resealed(f, status="exploded"),
    "other-case": lambda f: _resealed(f, k=7.0),
    "transient-failure": lambda f: _resealed(f, status="failed", failure=Failure.WALL_CLOCK.value),
}


@pytest.mark.parametrize("how", CORRUPTIONS)
def test_a_bad_cache_entry_is_reported_moved_aside_and_recomputed(how, tmp_path):
    engines, cases, clean = _first_sweep(tmp_path)
    victim = Cache(tmp_path).path(Point(engines[0], cases[1]).key)
    victim.write_text(CORRUPTIONS[how](victim))
    with pytest.warns(CacheWarning, match=re.escape(str(victim))):
        again = sweep(engines, cases, cache_dir=tmp_path, workers=1, progress=False)
    assert again.computed == 1 and again.cached == 2
    assert again.rows == clean.rows
    assert victim.with_suffix(".bad").exists() and _entry(victim)["row"] == clean.rows[1]


def test_the_cli_warns_in_one_line_and_goes_on(tmp_path, capsys):
    args = ["sweep", "--models", "f4", "--values", "0.1,0.5", "--cache", str(tmp_path / "c"), "--out",
            str(tmp_path / "s.csv"), "--workers", "1", "--no-progress"]
    assert main(args) == 0
    capsys.readouterr()
    victim = next((tmp_path / "c").glob("*.json"))
    victim.write_text("{")
    assert main(args) == 0
    out, err = capsys.readouterr()
    assert err.count("\n") == 1 and err.startswith(f"boomdeploy: warning: bad cache entry {victim}")
    assert "2 points (1 computed, 1 from the cache)" in out


# ------------------------------------------------------------ 3. fail early, keep what is done

@pytest.mark.parametrize("where,flag", [("cache", "--cache"), ("out", "--out"), ("cache-is-file", "--cache")])
def test_unwritable_paths_are_refused_before_the_first_point(where, flag, tmp_path, capsys):
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    cache, out = tmp_path / "c", tmp_path / "s.csv"
    if where == "cache":
        cache = blocker / "c"              # below a file: no folder can be made there
    elif where == "out":
        out = blocker / "s.csv"
    else:
        cache = blocker
    code = main(["sweep", "--models", "f4", "--values", "0.1,0.5", "--cache", str(cache), "--out", str(out),
                 "--workers", "1", "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2 and flag in err and len(err.splitlines()) == 1, err
    assert not list(tmp_path.glob("c/*.json"))                     # nothing was computed


@pytest.mark.parametrize("command", [["compare", "--k", "1", "--models", "f4,linear", "--out"],
                                     ["reproduce", "--quick", "--out"]], ids=["compare", "reproduce"])
def test_compare_and_reproduce_refuse_an_unwritable_out_at_once(command, tmp_path, capsys):
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    target = str(blocker / ("t.csv" if command[0] == "compare" else "o"))
    t0 = time.perf_counter()
    assert main([*command, target]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and len(err.splitlines()) == 1 and time.perf_counter() - t0 < 5


def test_a_failure_at_the_end_loses_nothing(tmp_path, capsys, monkeypatch):
    import boomdeploy.compare as compare

    args = ["sweep", "--models", "f4", "--values", "0.1,0.5,2", "--cache", str(tmp_path / "c"), "--out",
            str(tmp_path / "s.csv"), "--workers", "1", "--no-progress"]

    def disk_full(path, *a, **k):
        raise OSError(errno.ENOSPC, f"cannot write {path}: No space left on device")

    monkeypatch.setattr(compare, "write_table", disk_full)
    assert main(args) == 1
    err = capsys.readouterr().err
    assert "No space left" in err and "every point is in the cache" in err and "Traceback" not in err
    assert len(list((tmp_path / "c").glob("*.json"))) == 3
    monkeypatch.undo()
    assert main(args) == 0
    assert "3 points (0 computed, 3 from the cache)" in capsys.readouterr().out


def test_no_cache_computes_again_and_still_keeps_every_point(tmp_path, capsys):
    args = ["sweep", "--models", "f4", "--values", "0.1,0.5", "--cache", str(tmp_path / "c"), "--out",
            str(tmp_path / "s.csv"), "--workers", "1", "--no-progress"]
    assert main(args + ["--no-cache"]) == 0
    assert "2 points (2 computed, 0 from the cache)" in capsys.readouterr().out
    assert len(list((tmp_path / "c").glob("*.json"))) == 2
    assert main(args + ["--no-cache"]) == 0
    assert "2 points (2 computed, 0 from the cache)" in capsys.readouterr().out
    assert main(args) == 0
    assert "2 points (0 computed, 2 from the cache)" in capsys.readouterr().out


def test_an_os_error_names_the_file_not_its_temporary(tmp_path, monkeypatch):
    target = tmp_path / "t.csv"

    def fail(src, dst):
        raise OSError(errno.ENOSPC, "No space left on device", src)

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(OSError) as e:
        atomic_write(target, "x")
    assert str(target) in str(e.value) and ".tmp" not in str(e.value)
    assert not list(tmp_path.iterdir())                             # the temporary is gone


# ----------------------------------------------------------------------------- 4. no orphans

@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM], ids=["SIGKILL", "SIGTERM"])
@pytest.mark.slow
def test_pool_workers_end_with_their_parent(sig, tmp_path):
    p = start("sweep", "--models", SLOW_POINT, "--logspace", "0.5", "5", "4", "--workers", "2",
              "--cache", str(tmp_path / "c"), "--out", str(tmp_path / "p.csv"), "--no-progress")
    try:
        wait_for(lambda: len(group(p)) >= 3, what="two workers")
        workers = [pid for pid in group(p) if pid != p.pid]
        time.sleep(1.0)
        os.kill(p.pid, sig)                         # the parent alone, as `kill` or the OOM killer does
        p.wait(timeout=10)
        wait_for(lambda: not group(p), timeout=5, what="the orphaned workers to end")
        assert workers and not group(p)
    finally:
        for pid in group(p):                        # only on failure: this test's own processes
            os.kill(pid, signal.SIGKILL)
        cleanup(p)


@pytest.mark.slow
def test_sigkill_during_a_sweep_then_resume_gives_the_clean_rows(tmp_path):
    def args(cache, out):
        return ("sweep", "--models", QUICK_POINTS, "--logspace", "0.1", "3", "16", "--workers", "2", "--cache",
                str(cache), "--out", str(out), "--no-progress")

    cache = tmp_path / "c"
    p = start(*args(cache, tmp_path / "a.csv"))
    try:
        wait_for(lambda: len(list(cache.glob("*.json"))) >= 3, what="three points")
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
    finally:
        cleanup(p)
    kept = len(list(cache.glob("*.json")))
    assert 3 <= kept < 16                   # killed half-way (a temporary it leaves is never read)
    resumed = subprocess.run([sys.executable, "-m", "boomdeploy", *args(cache, tmp_path / "a.csv")],
                             capture_output=True, text=True, timeout=120)
    clean = subprocess.run([sys.executable, "-m", "boomdeploy", *args(tmp_path / "fresh", tmp_path / "b.csv")],
                           capture_output=True, text=True, timeout=120)
    assert resumed.returncode == clean.returncode == 0, resumed.stderr + clean.stderr
    assert f"16 points ({16 - kept} computed, {kept} from the cache)" in resumed.stdout
    data = [[{k: v for k, v in r.items() if k != "info"}              # info holds the wall time
             for r in csv.DictReader(line for line in (tmp_path / n).open() if not line.startswith("#"))]
            for n in ("a.csv", "b.csv")]
    assert data[0] == data[1] and len(data[0]) == 16


def test_concurrent_sweeps_on_one_cache_agree(tmp_path, capsys):
    def args(out):
        return ("sweep", "--models", "f4,f2", "--logspace", "0.05", "5", "60", "--workers", "1", "--cache",
                str(tmp_path / "c"), "--out", str(tmp_path / out), "--no-progress")

    procs = [start(*args(name)) for name in ("a.csv", "b.csv")]
    try:
        errs = [p.communicate(timeout=120)[1] for p in procs]
    finally:
        for p in procs:
            cleanup(p)
    assert [p.returncode for p in procs] == [0, 0], errs
    data = [[{k: v for k, v in r.items() if k != "info"}
             for r in csv.DictReader(line for line in (tmp_path / n).open() if not line.startswith("#"))]
            for n in ("a.csv", "b.csv")]
    assert data[0] == data[1] and len(data[0]) == 120
    assert main(list(args("c.csv"))) == 0
    assert "120 points (0 computed, 120 from the cache)" in capsys.readouterr().out    # all whole, valid


# --------------------------------------------------------------------------- 5. cost guards

@pytest.mark.parametrize("args,needle", [
    (["--n-el", "10000"], "--allow-expensive"),
    (["--n-el", "2", "--dtau", "1e-9"], "step counter"),
    (["--n-el", "2", "--dtau", "1e-9", "--allow-expensive"], "step counter"),
])
def test_expensive_runs_are_refused_before_they_start(args, needle, capsys):
    t0 = time.perf_counter()
    assert main(["run", "--model", "exudyn", "--k", "1", *args]) == 2
    err = capsys.readouterr().err
    assert needle in err and len(err.splitlines()) == 1 and time.perf_counter() - t0 < 5
    with pytest.raises(ParameterError, match="allow_expensive"):
        ExudynEngine(n_el=10000).check(Case(1.0))


def test_an_expensive_sweep_is_refused_before_its_first_point(tmp_path, capsys):
    code = main(["sweep", "--models", "f4,exudyn:n_el=10000", "--values", "1", "--cache", str(tmp_path / "c"),
                 "--out", str(tmp_path / "s.csv"), "--no-progress"])
    assert code == 2 and "--allow-expensive" in capsys.readouterr().err
    assert not list(tmp_path.glob("c/*.json"))


def test_the_cost_estimate_counts_the_post_lock_window():
    from boomdeploy.models.run import estimated_cost, locked_frequency
    from boomdeploy.models import build as B

    case = Case(0.3, m_T=1.0)
    bare, _ = estimated_cost(case, n_el=8, dtau=1e-3, tau_max=10.0)
    with_window, _ = estimated_cost(case, n_el=8, dtau=1e-3, tau_max=10.0, post_lock_periods=4)
    omega_1 = locked_frequency(B.spec(case, n_el=8))          # the model's own first locked mode
    window = (with_window - bare) / 8 * 1e-3
    assert window == pytest.approx(4 * 2 * math.pi / omega_1, rel=0.05)


def test_a_wall_clock_stop_reports_the_tau_it_reached():
    r = deploy(Case(1.0), n_el=2, dtau=1e-6, wall_limit=0.5, estimate=False)
    assert r.status is Status.FAILED and r.failure is Failure.WALL_CLOCK
    tau = float(re.search(r"at tau = (\S+)", r.reason).group(1))
    assert 0 < tau == pytest.approx(r.histories.tau[-1], rel=1e-5)


@pytest.mark.parametrize("args,flag", [
    (["run", "--model", "f4", "--k", "1", "--n-el", "8"], "--n-el"),
    (["run", "--model", "rigid", "--k", "1", "--dtau", "1e-4"], "--dtau"),
    (["sweep", "--param", "k", "--k", "1", "--values", "1,2"], "--k is swept"),
    (["sweep", "--param", "m_T", "--m-T", "2", "--k", "1", "--values", "1,2"], "--m-T is swept"),
    (["sweep", "--values", "1", "--scheduler", "tcp://127.0.0.1:1", "--workers", "2"], "--workers"),
])
def test_options_that_do_not_apply_are_refused(args, flag, capsys):
    assert main(args) == 2
    err = capsys.readouterr().err
    assert flag in err and len(err.splitlines()) == 1


# --------------------------------------------------------------------- 6. the smaller items

@pytest.mark.parametrize("args,flag", [
    (["run", "--model", "exudyn", "--k", "1", "--dtau", "10"], "dtau must be < tau_max"),
    (["sweep", "--param", "n_el", "--values", "nan", "--models", "exudyn", "--k", "1"], "--values"),
    (["sweep", "--param", "n_el", "--values", "inf", "--models", "exudyn", "--k", "1"], "--param n_el"),
    (["sweep", "--logspace", "nan", "1", "3"], "--logspace"),
    (["sweep", "--linspace", "0.1", "inf", "3"], "--linspace"),
    (["sweep", "--values", "1,nan"], "--values"),
])
def test_bad_values_name_the_option_they_came_from(args, flag, capsys):
    assert main(args) == 2
    err = capsys.readouterr().err
    assert flag in err and len(err.splitlines()) == 1 and "--k:" not in err


@pytest.mark.parametrize("status", list(Status))
def test_run_exit_status_says_the_status(status, monkeypatch, capsys):
    from boomdeploy.compare.engines import ReducedEngine

    from boomdeploy import Failure
    from boomdeploy.reduced import deploy

    def told(self, case):        # a result of that status that keeps the result schema (compare/schema.py)
        if status is Status.LOCKED:
            return deploy(case, "rigid")
        return Deployment(case, "f4", status, "told", failure=Failure.SOLVER if status is Status.FAILED else None)

    monkeypatch.setattr(ReducedEngine, "__call__", told)
    assert main(["run", "--k", "1"]) == EXIT[status.value]
    assert EXIT == {"locked": 0, "no-lockup": 3, "failed": 4}
    readme = (ROOT / "README.md").read_text()
    assert f"| `{status.value}` | {EXIT[status.value]} |" in readme


def test_real_runs_exit_by_their_status(capsys):
    assert main(["run", "--model", "f4", "--k", "1"]) == 0
    assert main(["run", "--model", "f1", "--k", "1"]) == 4                  # f1 blows up at k = 1


def test_a_closed_pipe_is_no_traceback():
    p = start("run", "--model", "f4", "--k", "1", "--json")
    p.stdout.close()                                  # the reader left before the first line (| head -0)
    err = p.stderr.read()
    p.wait(timeout=60)
    assert p.returncode == 128 + signal.SIGPIPE and "Traceback" not in err and "BrokenPipe" not in err, err


def test_duplicates_are_not_reported_as_cache_hits(tmp_path):
    """The CLI refuses a repeated value (tests/test_cost.py); the API still takes one, counted apart."""
    from boomdeploy.compare import sweep

    res = sweep([ReducedEngine("f4")], [Case(1.0), Case(1.0), Case(2.0)], cache_dir=tmp_path / "c", workers=1,
                progress=False)
    assert (len(res.rows), res.computed, res.cached, res.repeated) == (3, 2, 0, 1)


# ---------------------------------------------------------------------------- 7. the page

def test_the_reliability_page_names_only_tests_that_exist_and_every_test_here():
    page = (ROOT / "docs" / "reliability.md").read_text()
    named = re.findall(r"`tests/(test_\w+\.py)::(test_\w+)`", page)
    assert named
    for module, name in named:
        assert re.search(rf"^def {name}\(", (ROOT / "tests" / module).read_text(), re.M), (module, name)
    here = set(re.findall(r"^def (test_\w+)\(", Path(__file__).read_text(), re.M))
    assert here <= {n for m, n in named if m == "test_reliability.py"}, here - {n for _, n in named}
