"""Issue 22 (hardening) for `boomdeploy reproduce`: its progress estimates, its claims' stated causes,
its figures' limits and legends, and the package leaving matplotlib's backend alone."""
from __future__ import annotations

import io
import re
import threading
import time

import pytest

from boomdeploy.compare.progress import Progress


class Clock:
    """A clock the test moves."""

    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


class Terminal(io.StringIO):
    def isatty(self):
        return True


def staged(clock, total=100, **kw):
    p = Progress(stream=io.StringIO(), interval=0.0, clock=clock, **kw)
    p.stage("s")
    p.expect(total)
    return p


def run_points(p, clock, n, seconds_each, chunk=1):
    for _ in range(n // chunk):
        clock.t += seconds_each * chunk
        p.update(chunk)


@pytest.mark.parametrize("chunk", [1, 4])          # sweeps report points in chunks
@pytest.mark.parametrize("first, then", [(1.0, 10.0), (10.0, 1.0), (0.2, 0.2), (3.0, 0.5)])
def test_the_estimate_follows_the_stages_measured_rate_when_it_changes(first, then, chunk):
    """The rate is the stage's own, measured: after the start-up point, 1/4 of the stage at one rate
    then a change; once a quarter of the measured points ran at the new rate, the estimate is that
    rate times the points left."""
    clock = Clock()
    p = staged(clock, total=400)
    clock.t = 30.0                          # start-up: not a rate
    p.update(chunk)
    run_points(p, clock, 100, first, chunk)
    assert p.seconds_left() == pytest.approx(first * (400 - 100 - chunk))
    run_points(p, clock, 60, then, chunk)   # > 1/4 of the 160 measured: the window holds the new rate only
    left = 400 - 160 - chunk
    assert p.seconds_left() == pytest.approx(then * left)
    assert p._out.getvalue().splitlines()[-1].endswith(f"~{_dur(then * left)} left")


def _dur(s):
    s = int(round(s))
    return f"{s} s" if s < 60 else f"{s // 60} min {s % 60:02d} s"


def test_too_little_measured_says_estimating_and_no_number():
    clock = Clock()
    p = staged(clock, total=10)
    clock.t = 5.0
    p.update()                      # the first point: its wait is start-up, not a rate
    lines = p._out.getvalue().splitlines()
    assert lines == ["[1] s: 0/10 runs, 0 s, estimating", "[1] s: 1/10 runs, 5 s, estimating"]
    assert p.seconds_left() is None
    clock.t = 6.0
    p.update()
    assert p._out.getvalue().splitlines()[-1] == "[1] s: 2/10 runs, 6 s, ~8 s left"


def test_a_slow_run_makes_the_estimate_grow_not_stick():
    """After the last point, time passes with no new point: the estimate grows with it (the
    ticker redraws the line), rather than staying at the last number."""
    clock = Clock()
    p = staged(clock, total=20)
    p.update()
    run_points(p, clock, 8, 0.5)                     # 0.5 s a point: 11 left, ~6 s
    assert p.seconds_left() == pytest.approx(5.5)
    seen = []
    for wait in (5, 30, 60, 120):                    # a run that takes two minutes
        clock.t += wait
        p.tick()
        seen.append(p.seconds_left())
        assert p._out.getvalue().splitlines()[-1].endswith(f"~{_dur(seen[-1])} left")
    assert all(b > a for a, b in zip(seen, seen[1:])) and seen[-1] > 11 * 100


def test_each_stage_estimates_from_its_own_runs_only():
    clock = Clock()
    p = Progress(stages=2, stream=io.StringIO(), interval=0.0, clock=clock)
    p.stage("slow")
    p.expect(10)
    p.update()
    run_points(p, clock, 5, 100.0)
    p.stage("fast")
    p.expect(10)
    assert p.seconds_left() is None and p.line(False).endswith("estimating")  # nothing from "slow"
    p.update()
    assert p.line(False).endswith("estimating")
    run_points(p, clock, 3, 2.0)
    assert p.seconds_left() == pytest.approx(2.0 * 6)


def test_an_open_ended_stage_with_no_known_point_left_shows_no_estimate():
    clock = Clock()
    p = Progress(stream=io.StringIO(), interval=0.0, clock=clock)
    p.stage("map", open_ended=True)
    p.expect(3)
    p.update(3)
    assert p.line(False) == "[1] map: 3/3+ runs, 0 s"


def test_the_ticker_redraws_a_terminal_line_while_no_point_comes():
    """A real thread: with a clock 1000 x faster than the wall, waiting for a redraw of the line
    (within a generous time-out) shows the estimate grown; finish stops the thread."""
    start = time.monotonic()
    out = Terminal()
    p = Progress(stream=out, redraw=0.02, clock=lambda: 1000 * (time.monotonic() - start))
    p.stage("s")
    p.expect(100)
    p.update()
    p.update()
    first = out.getvalue().count("\r")
    deadline = time.monotonic() + 20
    while out.getvalue().count("\r") < first + 3 and time.monotonic() < deadline:
        time.sleep(0.01)
    assert out.getvalue().count("\r") >= first + 3
    p.finish()
    assert not any(t.name == "progress-ticker" for t in threading.enumerate())
    after = out.getvalue()
    time.sleep(0.1)
    assert out.getvalue() == after and after.endswith("\n")
