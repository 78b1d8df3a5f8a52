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


# ---------------------------------------------------------------------------------- claims' causes

import csv  # noqa: E402
from pathlib import Path  # noqa: E402

from boomdeploy.compare.claims import Cause, Claim, Fault, Verdict, _row  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def table_rows(path):
    return list(csv.DictReader(line for line in path.open() if not line.startswith("#")))


@pytest.mark.parametrize("verdict", list(Verdict))
@pytest.mark.parametrize("fault", list(Fault))
def test_a_claim_has_a_cause_exactly_when_it_does_not_agree(verdict, fault):
    cause = Cause(fault, "value 1.33 against 1.2")
    if verdict is Verdict.AGREES:
        Claim("C0", "x", "1.2", "1.2", verdict, "rule")
        with pytest.raises(ValueError, match="C0: verdict agrees with a cause"):
            Claim("C0", "x", "1.2", "1.2", verdict, "rule", cause=cause)
    else:
        with pytest.raises(ValueError, match=f"C0: verdict {verdict.value} without a cause"):
            Claim("C0", "x", "1.2", "1.33", verdict, "rule")
        c = Claim("C0", "x", "1.2", "1.33", verdict, "rule", cause=cause)
        assert c.row()["fault"] == fault.value and c.row()["cause"] == "value 1.33 against 1.2"


def test_a_claims_cause_is_asked_only_when_it_does_not_agree():
    asked = []

    def why():
        asked.append(1)
        return Cause(Fault.MEMO, "f2 levels off at 3.82", "E3")

    assert _row("C0", "x", "m", {"a": 1.0}, Verdict.AGREES, "r", cause=why).cause is None and not asked
    c = _row("C0", "x", "m", {"a": 1.0}, Verdict.DISAGREES, "r", cause=why)
    assert asked and str(c.cause) == "the memo is wrong (errata E3): f2 levels off at 3.82"


def test_every_erratum_a_cause_cites_is_in_errata_md():
    cited = set(re.findall(r'"(E\d+)"\)', (ROOT / "compare" / "claims.py").read_text()))
    listed = set(re.findall(r"^### (E\d+)\.", (ROOT / "docs" / "errata.md").read_text(), re.M))
    assert cited and cited <= listed


def test_every_non_agreeing_claim_of_reproduce_says_whose_fault_in_the_index(reproduce_quick):
    claims = table_rows(reproduce_quick / "claims.csv")
    index = (reproduce_quick / "index.md").read_text()
    faults = {f.value for f in Fault}
    assert any(c["verdict"] != "agrees" for c in claims)           # the quick run has some to explain
    for c in claims:
        line = next(x for x in index.splitlines() if x.startswith(f"| {c['id']}: "))
        cells = [x.strip() for x in re.split(r"(?<!\\)\|", line)[1:-1]]
        assert len(cells) == 3, line                               # |w/L| in a cell is escaped
        if c["verdict"] == "agrees":
            assert c["fault"] == c["cause"] == "" and cells[2] == ""
        else:
            assert c["fault"] in faults and re.search(r"\d", c["cause"]), c
            assert cells[1].startswith(c["verdict"]) and cells[2].startswith(c["fault"])
            assert re.search(r"\d", cells[2])
            if c["erratum"]:
                assert f"(errata {c['erratum']})" in cells[2]
