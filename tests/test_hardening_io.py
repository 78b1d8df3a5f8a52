"""Issue 22, hardening of the edges a hostile new user reaches first: cache entries that are no
regular file, Dask schedulers with no worker or no answer, bad input of every command, the help
texts and `compare`'s output.  Commands run as a user runs them, in a subprocess, where a hang or
an exit status is what is tested."""
import json
import math
import os
import re
import socket
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from boomdeploy.compare.cache import MAX_ENTRY

TIMEOUT = 90        # s: far beyond what each command takes; only a hang reaches it


def cli(*args, env=None, timeout=TIMEOUT):
    p = subprocess.run([sys.executable, "-m", "boomdeploy", *args], capture_output=True, text=True,
                       timeout=timeout, env=None if env is None else {**os.environ, **env})
    return p.returncode, p.stdout, p.stderr


def data_lines(csv_path: Path) -> list[str]:
    return [line for line in csv_path.read_text().splitlines() if not line.startswith("#")]


# ------------------------------------------------------------------ 1. cache entries of every kind

def _socket(p: Path):
    s = socket.socket(socket.AF_UNIX)
    s.bind(str(p))
    s.close()                       # the socket file stays


def _huge(p: Path, size: int):
    with open(p, "wb") as f:
        f.truncate(size)            # sparse: no disk used


def _symlink_to_entry(p: Path):
    real = p.with_name("elsewhere")
    os.replace(p, real)             # a valid entry, but reached through a link
    p.symlink_to(real)


def _folder_over_old_bad(p: Path):
    p.unlink()
    p.mkdir()
    (p / "x").write_text("x")
    p.with_suffix(".bad").write_text("an earlier bad entry")


ENTRY_KINDS = {
    "fifo": (lambda p: (p.unlink(), os.mkfifo(p)), "a FIFO"),
    "symlink to /dev/zero": (lambda p: (p.unlink(), p.symlink_to("/dev/zero")), "a symbolic link"),
    "symlink to /dev/null": (lambda p: (p.unlink(), p.symlink_to("/dev/null")), "a symbolic link"),
    "dangling symlink": (lambda p: (p.unlink(), p.symlink_to(p.with_name("nowhere"))), "a symbolic link"),
    "symlink to a valid entry": (_symlink_to_entry, "a symbolic link"),
    "empty folder": (lambda p: (p.unlink(), p.mkdir()), "a folder"),
    "folder over an old KEY.bad": (_folder_over_old_bad, "a folder"),
    "socket": (lambda p: (p.unlink(), _socket(p)), "a socket"),
    "one byte too big": (lambda p: _huge(p, MAX_ENTRY + 1), f"more than the {MAX_ENTRY}"),
    "64 GB sparse file": (lambda p: _huge(p, 64 * 2**30), f"more than the {MAX_ENTRY}"),
}
if os.geteuid() == 0:               # mknod needs CAP_MKNOD
    ENTRY_KINDS["character device (/dev/zero's)"] = (
        lambda p: (p.unlink(), os.mknod(p, stat.S_IFCHR | 0o600, os.makedev(1, 5))), "a character device")


@pytest.mark.slow
def test_cache_entries_that_are_no_regular_file_are_moved_aside_and_computed_again(tmp_path):
    """Each kind in one sweep (one point each): none is read (a FIFO or /dev/zero hung for ever),
    each is a one-line warning naming its path and what it is, moved to KEY.bad (without
    blocking), computed again, and the table equals the clean run's."""
    values = ",".join(f"{0.1 * (i + 1):g}" for i in range(len(ENTRY_KINDS)))
    cache, out = tmp_path / "c", tmp_path / "s.csv"
    args = ("sweep", "--models", "f4", "--values", values, "--cache", str(cache), "--out", str(out),
            "--workers", "1", "-q")
    code, _, err = cli(*args)
    assert code == 0, err
    clean = data_lines(out)
    entries = sorted(cache.glob("*.json"))
    assert len(entries) == len(ENTRY_KINDS)
    for entry, (make, _) in zip(entries, ENTRY_KINDS.values()):
        make(entry)
    code, stdout, err = cli(*args)
    assert code == 0, err
    assert f"{len(entries)} points ({len(entries)} computed, 0 from the cache)" in stdout
    warnings = err.splitlines()
    assert len(warnings) == len(entries), err
    for entry, (kind, (_, what)) in zip(entries, ENTRY_KINDS.items()):
        said = [w for w in warnings if str(entry) in w]
        assert len(said) == 1 and what in said[0] and said[0].startswith("boomdeploy: warning: bad cache entry"), \
            (kind, err)
        assert os.path.lexists(entry.with_suffix(".bad")), kind
        assert stat.S_ISREG(os.lstat(entry).st_mode), kind       # the recomputed entry, a plain file
    assert data_lines(out) == clean
    code, stdout, err = cli(*args)                              # healed: all read, nothing said
    assert code == 0 and err == "" and f"0 computed, {len(entries)} from the cache" in stdout


def test_a_fifo_put_after_the_check_is_opened_without_blocking(tmp_path):
    """The race between lstat and open: lstat is made to say "regular file" while a FIFO is
    there; the open does not wait for a writer, fstat finds the FIFO, and the entry is healed."""
    script = f"""
import os, stat, warnings
from pathlib import Path
from boomdeploy import Case
from boomdeploy.compare import get_engine
from boomdeploy.compare.cache import Cache, CacheWarning
cache = Cache.open({str(tmp_path)!r})
fifo = cache.path("k")
os.mkfifo(fifo)
real_lstat = os.lstat
small = cache.path("small")
small.write_text("{{}}")
regular = real_lstat(small)
os.lstat = lambda p, *a, **kw: regular if Path(p) == fifo else real_lstat(p, *a, **kw)
with warnings.catch_warnings(record=True) as w:
    warnings.simplefilter("always")
    assert cache.load("k", get_engine("f4").key, Case(1.0)) is None
os.lstat = real_lstat
assert len(w) == 1 and w[0].category is CacheWarning and "a FIFO" in str(w[0].message), [str(x.message) for x in w]
assert stat.S_ISFIFO(os.lstat(fifo.with_suffix(".bad")).st_mode) and not os.path.lexists(fifo)
print("ok")
"""
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=TIMEOUT)
    assert p.returncode == 0 and p.stdout.strip() == "ok", p.stderr


def _cache_kind(tmp_path: Path, kind: str) -> Path:
    p = tmp_path / "cache"
    if kind == "fifo":
        os.mkfifo(p)
    elif kind == "regular file":
        p.write_text("x")
    elif kind == "symlink to /dev/zero":
        p.symlink_to("/dev/zero")
    elif kind == "dangling symlink":
        p.symlink_to(tmp_path / "nowhere")
    elif kind == "below a file":
        (tmp_path / "f").write_text("x")
        p = tmp_path / "f" / "cache"
    return p


@pytest.mark.parametrize("kind", ["fifo", "regular file", "symlink to /dev/zero", "dangling symlink", "below a file"])
@pytest.mark.slow
def test_a_cache_folder_that_is_no_folder_is_refused_at_once(kind, tmp_path):
    cache = _cache_kind(tmp_path, kind)
    code, stdout, err = cli("sweep", "--models", "f4", "--values", "0.5", "--cache", str(cache), "--out",
                            str(tmp_path / "s.csv"), "--workers", "1", "-q")
    assert code == 2 and len(err.splitlines()) == 1 and "--cache" in err and "Traceback" not in err, err
    assert stdout == "" and not (tmp_path / "s.csv").exists()


# ------------------------------------------------------------------ 2, 3. Dask schedulers

def slow_f4(case, seconds="0.4"):
    """An engine word for the Dask tests (``test_hardening_io:slow_f4``): the f4 level, slowed
    so that a sweep is still running when its workers or its scheduler are taken away."""
    import time

    from boomdeploy.reduced import deploy

    time.sleep(float(seconds))
    return deploy(case, "f4")


TESTS = Path(__file__).resolve().parent
DASK_ENV = {"DASK_BOOMDEPLOY__WORKER_WAIT": "3", "DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT": "3s",
            "PYTHONPATH": os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")])}


@pytest.fixture
def cluster(monkeypatch):
    """A local Dask scheduler on 127.0.0.1 with no worker; its workers (added by a test) can
    import this module (slow_f4)."""
    distributed = pytest.importorskip("distributed")
    monkeypatch.setenv("PYTHONPATH", DASK_ENV["PYTHONPATH"])
    with distributed.LocalCluster(n_workers=0, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cl:
        yield cl


def dask_sweep(tmp_path, scheduler, values="0.1,0.2", models="f4", **env):
    return subprocess.Popen(
        [sys.executable, "-m", "boomdeploy", "sweep", "--models", models, "--values", values, "--cache",
         str(tmp_path / "c"), "--out", str(tmp_path / "s.csv"), "-q", "--scheduler", scheduler],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=TESTS, env={**os.environ, **DASK_ENV, **env})


@pytest.mark.parametrize("address", [
    "garbage", "tcp://127.0.0.1", "tcp://[::1]", "", " ", "tcp://:8786", "127.0.0.1:", "tcp://127.0.0.1:0",
    "tcp://127.0.0.1:65536", "tcp://127.0.0.1:-1", "tcp://127.0.0.1:port", "foo://127.0.0.1:8786",
    "http//127.0.0.1:8786", " tcp://127.0.0.1:8786", "inproc://127.0.0.1/1/1",
])
def test_a_malformed_scheduler_address_is_bad_input_checked_first(address, tmp_path):
    code, stdout, err = cli("sweep", "--values", "0.5", "--cache", str(tmp_path / "c"), "--out",
                            str(tmp_path / "s.csv"), "-q", "--scheduler", address)
    assert code == 2 and len(err.splitlines()) == 1 and "--scheduler" in err and "Traceback" not in err, err
    assert stdout == "" and not (tmp_path / "c").exists()        # before anything was made


@pytest.mark.slow
def test_an_unreachable_scheduler_is_one_line_naming_it(tmp_path):
    with socket.socket() as s:          # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        address = f"tcp://127.0.0.1:{s.getsockname()[1]}"
    p = dask_sweep(tmp_path, address)
    stdout, err = p.communicate(timeout=TIMEOUT)
    assert p.returncode == 1 and stdout == "", err
    assert err.splitlines()[-1].startswith(f"boomdeploy: error: no Dask scheduler answers at {address}")
    assert "Traceback" not in err and "nothing was computed" in err


@pytest.mark.slow
def test_a_scheduler_with_no_worker_is_said_at_once_then_the_sweep_stops(cluster, tmp_path):
    p = dask_sweep(tmp_path, cluster.scheduler_address)
    stdout, err = p.communicate(timeout=TIMEOUT)
    lines = err.splitlines()
    assert p.returncode == 1 and stdout == "", err
    assert lines[0] == (f"boomdeploy: warning: no worker is connected to the Dask scheduler "
                        f"{cluster.scheduler_address}: waiting 3 s for one, then stopping"), err
    assert lines[-1] == (f"boomdeploy: error: no worker connected to the Dask scheduler {cluster.scheduler_address} "
                         f"for 3 s: stopped; the 0 points computed before are in the cache {tmp_path / 'c'}"), err
    assert "Traceback" not in err


def _cached(tmp_path) -> int:
    return len(list((tmp_path / "c").glob("*.json")))


def _wait_for_points(p, tmp_path, n):
    import time

    t0 = time.monotonic()
    while _cached(tmp_path) < n:
        assert p.poll() is None, p.communicate()
        assert time.monotonic() - t0 < TIMEOUT, "no point finished"
        time.sleep(0.1)


VALUES = ",".join(f"{0.1 * i:g}" for i in range(1, 13))     # 12 points of 0.4 s


@pytest.mark.slow
def test_workers_gone_mid_sweep_is_said_the_sweep_stops_and_resumes_from_the_cache(cluster, tmp_path):
    cluster.scale(1)
    p = dask_sweep(tmp_path, cluster.scheduler_address, VALUES, "test_hardening_io:slow_f4")
    _wait_for_points(p, tmp_path, 2)
    cluster.scale(0)
    stdout, err = p.communicate(timeout=TIMEOUT)
    done = _cached(tmp_path)
    assert p.returncode == 1 and stdout == "", err
    assert f"boomdeploy: warning: no worker is connected to the Dask scheduler {cluster.scheduler_address}" in err
    assert err.splitlines()[-1].startswith(
        f"boomdeploy: error: no worker connected to the Dask scheduler {cluster.scheduler_address} for 3 s: stopped; "
        f"the {done} points computed before are in the cache"), err
    assert 2 <= done < 12
    code, stdout, err = cli("sweep", "--models", "test_hardening_io:slow_f4", "--values", VALUES, "--cache",
                            str(tmp_path / "c"), "--out", str(tmp_path / "s.csv"), "-q", "--workers", "1",
                            env={"PYTHONPATH": DASK_ENV["PYTHONPATH"]})
    assert code == 0 and f"12 points ({12 - done} computed, {done} from the cache)" in stdout, err


@pytest.mark.slow
def test_a_scheduler_gone_mid_sweep_stops_it_in_one_line(cluster, tmp_path):
    cluster.scale(1)
    p = dask_sweep(tmp_path, cluster.scheduler_address, VALUES, "test_hardening_io:slow_f4")
    _wait_for_points(p, tmp_path, 2)
    cluster.close()
    stdout, err = p.communicate(timeout=TIMEOUT)
    done = _cached(tmp_path)
    assert p.returncode == 1 and stdout == "", err
    assert err.splitlines()[-1].startswith(
        f"boomdeploy: error: lost the Dask scheduler {cluster.scheduler_address}"), err
    assert f"stopped; the {done} points computed before are in the cache" in err.splitlines()[-1]
    assert "Traceback" not in err


@pytest.mark.parametrize("wait", [-1, math.nan, "soon", "-5s", [3]])
def test_a_bad_worker_wait_is_refused_before_the_sweep(wait, tmp_path):
    from boomdeploy import Case, ParameterError
    from boomdeploy.compare import get_engine, sweep

    with pytest.raises(ParameterError, match="worker_wait"):
        sweep([get_engine("f4")], [Case(0.5)], scheduler="tcp://127.0.0.1:8786", worker_wait=wait,
              cache_dir=tmp_path / "c", progress=False)
    assert not (tmp_path / "c").exists()


def test_a_bad_worker_wait_in_the_environment_is_exit_2_naming_it(tmp_path):
    code, _, err = cli("sweep", "--values", "0.5", "--cache", str(tmp_path / "c"), "--out", str(tmp_path / "s.csv"),
                       "-q", "--scheduler", "tcp://127.0.0.1:8786", env={"DASK_BOOMDEPLOY__WORKER_WAIT": "soon"})
    assert code == 2 and len(err.splitlines()) == 1 and "DASK_BOOMDEPLOY__WORKER_WAIT" in err, err


# ------------------------------------------------------------------ 6. compare's output

COMPARE_CASES = [
    ("--k", "0.5", "--models", "f4,linear,f1"),                            # a failed model: nan cells
    ("--k", "0.3", "--m-R", "2", "--zeta", "0.02", "--models", "f4,rigid", "--post-lock", "1"),
    ("--k", "1", "--models", "ritz:modes=2,ritz:modes=4"),                 # one engine twice: named by word
]


@pytest.mark.parametrize("args", COMPARE_CASES)
@pytest.mark.slow
def test_compare_prints_its_table_first_and_the_rest_only_with_json(args, tmp_path):
    code, table, err = cli("compare", *args, "--out", str(tmp_path / "e.csv"))
    assert code == 0, err
    lines = table.splitlines()
    assert lines[0].startswith("| model | against | status |") and lines[1].startswith("|---|")
    rows = [line for line in lines if line.startswith("| ") and not line.startswith("| model")]
    models = args[args.index("--models") + 1].split(",")
    assert [r.split(" | ")[0][2:] for r in rows] == models[1:]
    assert "provenance" not in table and '"case"' not in table and "engines" not in table
    head = (tmp_path / "e.csv").read_text().splitlines()
    assert [h.split(":")[0] for h in head[:5]] == ["# case", "# reference", "# engines", "# results", "# provenance"]

    code, out, err = cli("compare", *args, "--json", "--out", str(tmp_path / "j.md"))
    assert code == 0, err
    record = json.loads(out, parse_constant=lambda c: pytest.fail(f"{c} is not JSON"))   # one object, nothing else
    assert set(record) == {"case", "reference", "engines", "results", "rows", "provenance"}
    assert record["reference"] == models[0] and len(record["results"]) == len(models)
    assert [r["model"] for r in record["rows"]] == models[1:]
    assert record["provenance"]["boomdeploy"] and record["case"]["k"] == float(args[1])
    for r in record["rows"]:            # the same numbers as the table (nan: null, its empty cell)
        csv_row = next(line for line in data_lines(tmp_path / "e.csv")[1:] if line.startswith(r["model"] + ","))
        cells = csv_row.split(",")[4:17]
        values = [r[c] for c in ("tau_end", "theta_max_abs", "theta_rms", "v_max_abs", "v_rms", "w_max_abs",
                                 "w_rms", "d_tau_D", "d_w_lock", "d_M_R_peak", "bars_tau_D", "bars_w_lock",
                                 "bars_M_R_peak")]
        assert cells == ["" if v is None else f"{v:.10g}" for v in values]
    assert (tmp_path / "j.md").read_text().startswith(f"# Errors against {record['reference']}\n\n- case: ")


# ------------------------------------------------------------------ 5. the help

def _subparsers():
    import argparse

    from boomdeploy.cli.parser import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return parser, sub.choices


def _options():
    """(command, action, required) for every argument of every subcommand but -h."""
    import argparse

    _, commands = _subparsers()
    for name, sp in commands.items():
        in_required_group = {id(a) for g in sp._mutually_exclusive_groups if g.required for a in g._group_actions}
        for action in sp._actions:
            if not isinstance(action, argparse._HelpAction):
                yield name, action, action.required or id(action) in in_required_group or not action.option_strings


def test_boomdeploy_help_says_what_the_tool_does_and_lists_the_commands():
    code, out, err = cli("--help")
    assert code == 0 and err == ""
    _, commands = _subparsers()
    first = out.split("\n\n")[1].replace("\n", " ")
    assert first.startswith("Deploy flexible space booms") and "command line" not in first.lower()
    assert all(name in first for name in commands)
    assert set(commands) == {"run", "compare", "sweep", "simulate", "certify", "reproduce"}


@pytest.mark.parametrize("command,dest", [(c, a.dest) for c, a, _ in _options()])
def test_every_option_has_help_that_states_its_default(command, dest):
    action, required = next((a, r) for c, a, r in _options() if c == command and a.dest == dest)
    assert action.help and len(action.help) > 10, (command, action.option_strings)
    if required:
        return
    assert re.search(r"\bdefault\b", action.help), (command, action.option_strings, action.help)
    if action.default not in (None, False):
        assert re.search(r"default:? " + re.escape(str(action.default)), action.help), \
            (command, action.option_strings, action.default, action.help)


# ------------------------------------------------------------------ 4. bad input of every command

def test_a_pool_has_no_more_processes_than_chunks(monkeypatch):
    """--workers 100000 forked 100000 processes (a pool starts all its workers at once); now such a
    number is refused (tests/test_cost.py), and the most the machine takes still forks one a chunk."""
    from boomdeploy import Case
    import importlib

    from boomdeploy.cost import max_workers

    from boomdeploy.compare import get_engine, sweep

    sweep_module = importlib.import_module("boomdeploy.compare.sweep")
    asked = []
    real = sweep_module.start_pool
    monkeypatch.setattr(sweep_module, "start_pool", lambda n: asked.append(n) or real(min(n, 2)))
    cases = [Case(k) for k in (0.1, 0.2, 0.3, 0.4)]
    result = sweep([get_engine("f4")], cases, workers=max_workers(), progress=False)
    assert asked == [3] and result.computed == 4       # the first point before the pool, 3 chunks of 1
    assert [r["k"] for r in result.rows] == [0.1, 0.2, 0.3, 0.4]


@pytest.mark.slow
def test_a_scheduler_that_stops_answering_stops_the_sweep_in_one_line(tmp_path):
    """A `dask scheduler` process stopped (SIGSTOP) keeps its connection open and answers nothing:
    the sweep's next look at its workers waits for dask's connect time-out, not for ever."""
    import signal
    import time

    pytest.importorskip("distributed")
    file = tmp_path / "scheduler.json"
    scheduler = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                  "--port", "0", "--no-dashboard", "--scheduler-file", str(file)],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        t0 = time.monotonic()
        while not file.exists() or not file.read_text():
            assert time.monotonic() - t0 < TIMEOUT and scheduler.poll() is None, "the scheduler did not start"
            time.sleep(0.1)
        address = json.loads(file.read_text())["address"]
        p = dask_sweep(tmp_path, address, DASK_BOOMDEPLOY__WORKER_WAIT="600")   # it stops for the silence
        assert "no worker is connected" in p.stderr.readline()    # the sweep is looking: stop the scheduler
        scheduler.send_signal(signal.SIGSTOP)
        stdout, err = p.communicate(timeout=TIMEOUT)
    finally:
        scheduler.kill()
        scheduler.send_signal(signal.SIGCONT)
        scheduler.wait()
    assert p.returncode == 1 and stdout == "", err
    assert err.splitlines()[-1] == (f"boomdeploy: error: the Dask scheduler {address} did not answer for 3 s: stopped; "
                                    f"the 0 points computed before are in the cache {tmp_path / 'c'}"), err

