"""The progress display (compare/progress.py): stage, points done of all, time left; plain lines
off a terminal, one redrawn line on it, nothing when disabled; a sweep counts into the caller's stage."""
import io
import re

from boomdeploy import Case
from boomdeploy.compare import Adapter, sweep
from boomdeploy.compare.progress import Progress, counting
from boomdeploy.reduced import deploy


class Terminal(io.StringIO):
    def isatty(self):
        return True


def rigid(case):
    return deploy(case, "rigid")


def test_plain_lines_off_a_terminal():
    out = io.StringIO()
    p = Progress(stages=2, stream=out, interval=0.0)
    p.stage("first")
    p.expect(4, cached=1)
    p.update(1)
    p.update(1)
    p.update(1)
    p.stage("second")          # no points: a line when it ends only
    p.finish()
    lines = out.getvalue().splitlines()
    assert "\r" not in out.getvalue() and "\x1b" not in out.getvalue()
    assert lines[0] == "[1/2] first: 1/4 runs, 0 s, estimating"          # nothing computed yet: no estimate
    assert lines[1] == "[1/2] first: 2/4 runs, 0 s, estimating"  # the first point's wait is the start-up
    assert re.fullmatch(r"\[1/2\] first: 3/4 runs, \d+ s, ~\d+ s left", lines[2])
    assert lines[-2] == "[1/2] first: 4 runs (1 cached), done in 0 s"
    assert lines[-1] == "[2/2] second: done in 0 s"


def test_a_reserved_total_does_not_grow_sweep_by_sweep():
    """A stage that knows its sweeps reserves their points: the total is the whole stage's from the
    start; an open-ended one (the threshold map) marks its known-so-far total "+" and names the
    part that runs."""
    out = io.StringIO()
    p = Progress(stages=2, stream=out, interval=0.0)
    p.stage("figs")
    p.reserve(6)
    p.expect(2)
    p.update(2)
    p.expect(4, cached=1)
    p.update(3)
    p.stage("map", open_ended=True)
    p.detail("exudyn: bisection 1 of 6")
    p.expect(3)
    p.update(3)
    p.finish()
    lines = out.getvalue().splitlines()
    totals = {int(m.group(1)) for x in lines if x.startswith("[1/2]") and (m := re.search(r"/(\d+) runs", x))}
    assert totals == {6}
    assert "[1/2] figs: 6 runs (1 cached), done in 0 s" in lines
    assert any(re.match(r"\[2/2\] map \(exudyn: bisection 1 of 6\): \d/3\+ runs", x) for x in lines)
    assert lines[-1] == "[2/2] map: 3 runs, done in 0 s"


def test_plain_lines_are_throttled():
    out = io.StringIO()
    p = Progress(stream=out, interval=3600.0)
    p.stage("long")
    p.expect(1000)
    for _ in range(1000):
        p.update()
    p.finish()
    assert out.getvalue().splitlines() == ["[1] long: 1000 runs, done in 0 s"]


def test_one_line_redrawn_on_a_terminal(monkeypatch):
    monkeypatch.setenv("COLUMNS", "200")
    out = Terminal()
    p = Progress(stages=1, stream=out, redraw=0.0)
    with p:
        p.stage("fig")
        p.expect(3)
        p.update()
        p.update()
        p.update()
    text = out.getvalue()
    assert text.count("\n") == 1 and text.endswith("\r[1/1] fig: 3 runs, done in 0 s\x1b[K\n")
    assert "\r[1/1] fig: 1/3 runs, 0 s, estimating\x1b[K" in text    # the start-up: no estimate yet
    assert "\r[1/1] fig: 2/3 runs, 0 s, ~0 s left\x1b[K" in text


def test_disabled_writes_nothing():
    out = io.StringIO()
    p = Progress(enabled=False, stream=out, interval=0.0)
    p.stage("x")
    p.expect(3)
    p.update(3)
    p.finish()
    assert out.getvalue() == ""


def test_counting_uses_the_callers_stage_or_its_own():
    out = io.StringIO()
    p = Progress(stream=out, interval=3600.0)
    p.stage("job")
    with counting(p, "ignored", 3, cached=1) as bar:
        assert bar is p
        bar.update(2)
    with counting(p, "ignored", 2) as bar:
        bar.update(2)
    p.finish()
    assert out.getvalue().splitlines() == ["[1] job: 5 runs (1 cached), done in 0 s"]
    with counting(False, "own", 1) as bar:
        assert bar is not p and not bar.enabled


def test_sweeps_count_into_one_stage(tmp_path, capsys):
    cases = [Case(k) for k in (0.1, 1.0, 10.0)]
    engine = Adapter("toy", rigid, "1")
    p = Progress(stages=1)                                  # stderr, captured: not a terminal
    p.stage("two sweeps")
    first = sweep([engine], cases, cache_dir=tmp_path, workers=1, progress=p)
    again = sweep([engine], cases + [Case(3.0)], cache_dir=tmp_path, workers=1, progress=p)
    p.finish()
    assert first.computed == 3 and again.computed == 1
    last = capsys.readouterr().err.splitlines()[-1]
    assert re.fullmatch(r"\[1/1\] two sweeps: 7 runs \(3 cached\), done in \d+ s", last), last


def test_a_sweep_alone_shows_its_own_stage(capsys):
    sweep([Adapter("toy", rigid, "1")], [Case(1.0)], workers=1)
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 1 and re.fullmatch(r"\[1\] sweep of toy: 1 runs, done in \d+ s", lines[0]), lines


def test_a_stage_stopped_by_an_error_says_so():
    out = io.StringIO()
    try:
        with Progress(stages=2, stream=out, interval=3600.0) as p:
            p.stage("long")
            p.expect(10)
            p.update(4)
            raise KeyboardInterrupt
    except KeyboardInterrupt:
        pass
    assert out.getvalue().splitlines() == ["[1/2] long: stopped after 4/10 runs, 0 s"]


def test_a_terminal_line_is_cut_to_its_width(monkeypatch):
    monkeypatch.setenv("COLUMNS", "30")
    out = Terminal()
    with Progress(stream=out, redraw=0.0) as p:
        p.stage("a stage with a long name that would wrap")
        p.expect(5)
        p.update()
    assert all(len(part.replace("\x1b[K", "")) <= 29 for part in out.getvalue().replace("\n", "").split("\r"))


def test_the_estimate_leaves_out_the_wait_for_the_first_point(monkeypatch):
    """The first point's wait holds the start-up (imports, compiled code, the pool): a new user's
    38 s run said "~16 min 47 s left" after it.  The rate is taken from the points after it."""
    import boomdeploy.compare.progress as P

    clock = [0.0]
    monkeypatch.setattr(P.time, "monotonic", lambda: clock[0])
    out = io.StringIO()
    p = Progress(stream=out, interval=0.0)
    p.stage("s")
    p.expect(11)
    clock[0] = 20.0
    p.update()              # 20 s of start-up
    clock[0] = 21.0
    p.update()              # then 1 s a point: 9 left
    assert out.getvalue().splitlines()[-1] == "[1] s: 2/11 runs, 21 s, ~9 s left"
