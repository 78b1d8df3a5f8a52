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

from boomdeploy.compare.claims import Cause, Claim, Fault, Verdict  # noqa: E402
from boomdeploy.compare.reproduce.verdict import ClaimCheck, Finding  # noqa: E402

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

    def judged(verdict):
        return ClaimCheck("C0", "x", "m", "r", lambda evidence: Finding({"a": 1.0}, verdict, why))(None)

    assert judged(Verdict.AGREES).cause is None and not asked
    c = judged(Verdict.DISAGREES)
    assert asked and str(c.cause) == "the memo is wrong (errata E3): f2 levels off at 3.82" and c.ours == "a: 1"


def test_every_erratum_a_cause_cites_is_in_errata_md():
    claims = (ROOT / "compare" / "reproduce").glob("claims*.py")
    cited = {e for f in claims for e in re.findall(r'"(E\d+)"\)', f.read_text())}
    listed = set(re.findall(r"^### (E\d+)\.", (ROOT / "docs" / "errata.md").read_text(), re.M))
    assert cited and cited <= listed


@pytest.mark.slow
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


# ----------------------------------------------------------------------------- figures: limits, legends

import os  # noqa: E402
import shutil  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402

import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402

from boomdeploy.compare import figures  # noqa: E402


def _points_along(path, step=1.0):
    """Display points every ``step`` pixels along a path's segments (independent of matplotlib's
    path-box tests)."""
    v = path.vertices
    out = [v[np.isfinite(v).all(axis=1)]]
    for a, b in zip(v[:-1], v[1:]):
        if np.isfinite(a).all() and np.isfinite(b).all():
            n = int(np.hypot(*(b - a)) / step) + 2
            out.append(a + np.linspace(0, 1, n)[:, None] * (b - a))
    return np.concatenate(out)


def legend_overlaps(ax):
    """Whether the legend's box (shrunk by 1 px) holds a point of a line or band of ``ax``."""
    legend = ax.get_legend()
    box = legend.get_window_extent(ax.figure.canvas.get_renderer()).expanded(1, 1).padded(-1)
    for line in ax.lines:
        pts = line.get_transform().transform_path(line.get_path())
        if box.count_contains(_points_along(pts) if line.get_linestyle() not in ("None", "none") else pts.vertices):
            return True
    for coll in ax.collections:
        for path in coll.get_paths():
            p = coll.get_transform().transform_path(path)
            corners = [(box.x0, box.y0), (box.x1, box.y0), (box.x0, box.y1), (box.x1, box.y1)]
            if box.count_contains(_points_along(p)) or (not isinstance(coll, LineCollection)
                                                        and any(p.contains_point(c) for c in corners)):
                return True
    return False


def data_figure(logy=False):
    fig, ax = figures._fig("synthetic")
    x = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    y = np.array([0.2, 0.4, 0.6, 0.8, 1.0])
    ax.plot(x, y, label="data")
    if logy:
        ax.set_yscale("log")
    return fig, ax, x, y


@pytest.mark.parametrize("logy", [False, True])
@pytest.mark.parametrize("err", [5.0, 0.15, 0.01, 0.0, np.nan])
def test_an_error_bar_beyond_the_data_is_cut_at_the_axis_and_marked(logy, err):
    """The y limits are the data's (with the points), whatever the error bars; a bar beyond them
    ends at the axis, with a triangle there pointing out, in the legend."""
    fig, ax, x, y = data_figure(logy)
    _, ref, *_ = data_figure(logy)
    ref.plot([2.5], [0.25], ls="none")
    ref.autoscale_view()
    lo, hi = ref.get_ylim()                         # the data's limits, no error bar drawn
    cut_low, cut_high = bool(0.25 - err < lo), bool(0.25 + err > hi)
    assert (cut_low and cut_high) == (err == 5.0)
    cut = figures.errorbars_within(ax, [2.5], [0.25], [err], label="ref", fmt="o", color="k")
    assert ax.get_ylim() == pytest.approx((lo, hi))
    for coll in ax.collections:
        for seg in coll.get_segments():
            assert lo - 1e-12 <= seg[:, 1].min() and seg[:, 1].max() <= hi + 1e-12
    marks = [line for line in ax.lines if line.get_marker() in ("v", "^")]
    assert sorted(m.get_marker() for m in marks) == ["^"] * cut_high + ["v"] * cut_low
    assert cut == cut_low + cut_high
    for m in marks:
        assert m.get_ydata()[0] == (lo if m.get_marker() == "v" else hi) and not m.get_clip_on()
    labels = [t.get_text() for t in figures.place_legend(ax).get_texts()]
    assert (figures.CLIPPED in labels) == bool(cut) and labels.count(figures.CLIPPED) <= 1


def test_the_legend_goes_where_no_data_is_or_outside():
    fig, ax, x, y = data_figure()
    legend = figures.place_legend(ax)
    assert not legend_overlaps(ax) and legend.get_bbox_to_anchor().x0 <= ax.bbox.x1
    fig, ax = figures._fig()
    for level in np.linspace(0, 1, 40):          # lines everywhere: no free place inside
        ax.plot([0, 1], [level, level], label=f"{level:.2f}" if level < 0.1 else figures.NOLEGEND)
    ax.axhline(0.5, label="crossing")
    legend = figures.place_legend(ax)
    box = legend.get_window_extent(fig.canvas.get_renderer())
    assert box.x0 >= ax.bbox.x1 and not legend_overlaps(ax)


@pytest.fixture(scope="module")
def drawings(reproduce_quick, tmp_path_factory, monkeypatch_module):
    """Every figure reproduce --quick makes, drawn again (from a copy of the session's run: its cache,
    without its manifest, so that the drawings are queued again)."""
    from boomdeploy.compare import reproduce as R

    out = tmp_path_factory.mktemp("redraw") / "out"
    shutil.copytree(reproduce_quick, out)
    (out / "cache" / "manifest.json").unlink()
    got = {}
    monkeypatch_module.setattr(R.Run, "render", lambda run: got.update({n: d for n, d in run.figures}))
    R.reproduce(out, R.QUICK, workers=1, progress=False)
    return got


@pytest.fixture(scope="module")
def monkeypatch_module():
    with pytest.MonkeyPatch.context() as mp:
        yield mp


@pytest.mark.slow
def test_every_figure_of_reproduce_labels_its_lines_keeps_its_legend_off_data(drawings):
    from tests.test_reproduce import FIGURES

    assert set(drawings) == set(FIGURES)
    for name, draw in drawings.items():
        fig = draw()
        fig.canvas.draw()
        for ax in fig.axes:
            in_containers = {id(a) for c in ax.containers for a in c.get_children()}
            legend = ax.get_legend()
            shown = {t.get_text() for t in legend.get_texts()} if legend else set()
            bands = [c for c in ax.collections if isinstance(c, PolyCollection)]   # not a colour bar's mesh
            for artist in [*ax.lines, *bands]:
                label = artist.get_label()
                if id(artist) in in_containers:
                    continue                        # an error bar's parts: the container is labelled
                assert label == figures.NOLEGEND or (not label.startswith("_") and label in shown), (name, label)
            for c in ax.containers:
                assert c.get_label() in shown, name
            if legend is not None:
                assert not legend_overlaps(ax), name
        if name in ("fig5a_tau_D", "fig6a_w_lock"):     # the reference table's error bars
            ax = fig.axes[0]
            lo, hi = ax.get_ylim()
            data = np.concatenate([line.get_ydata() for line in ax.lines if line.get_label() != figures.CLIPPED
                                   and line.get_marker() in ("None", "none", "")])
            assert lo <= np.nanmin(data) and np.nanmax(data) <= hi
            for seg in (s for c in ax.collections if isinstance(c, LineCollection) for s in c.get_segments()):
                assert lo - 1e-9 <= seg[:, 1].min() and seg[:, 1].max() <= hi + 1e-9, name


def test_the_package_sets_no_matplotlib_backend_and_draws_headless(tmp_path):
    """Importing every module that plots, and drawing a figure to PNG with no display, calls
    matplotlib.use nowhere; compare.figures draws without pyplot."""
    code = """
import sys, matplotlib
def refuse(*a, **k):
    raise AssertionError("matplotlib.use called")
matplotlib.use = refuse
import boomdeploy.compare.figures as F, boomdeploy.compare.reproduce, boomdeploy.compare.claims
import numpy as np
fig = F.fig4(np.linspace(0, 2, 50), {"k = 1": np.linspace(0, 2, 50)}, {"k = 1": 1.5})
fig.savefig(sys.argv[1])
assert "matplotlib.pyplot" not in sys.modules
import boomdeploy.models.plotting, boomdeploy.compare.certify_plots
print("ok")
"""
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "MPLBACKEND", "WAYLAND_DISPLAY")}
    r = subprocess.run([sys.executable, "-c", code, str(tmp_path / "f.png")], capture_output=True, text=True,
                       env=env, timeout=120)
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stderr
    assert (tmp_path / "f.png").read_bytes()[:4] == b"\x89PNG"


def test_empty_updates_are_no_rate():
    clock = Clock()
    p = staged(clock, total=10)
    p.update()
    clock.t = 50.0
    p.update(0)
    assert p.seconds_left() is None and p.line(False).endswith("estimating")


def test_a_new_sweep_is_estimated_at_its_own_pace_once_measured():
    """A stage of cheap runs, then a sweep of costly ones (the threshold map: f4, then Exudyn): from
    the costly sweep's first point on, the estimate is its pace, not the stage's average; before
    it, the stage's rate counted up to now (growing)."""
    clock = Clock()
    p = staged(clock, total=300)
    p.update()
    run_points(p, clock, 200, 0.05)             # cheap sweep
    p.expect(100)                               # a costly one starts
    before = p.seconds_left()
    clock.t += 20.0                              # its first point takes 20 s
    grown = p.seconds_left()
    assert grown > before
    p.update()
    assert p.seconds_left() == pytest.approx(20.0 * (400 - 202))
    run_points(p, clock, 4, 10.0)                # then 10 s a point: the latest quarter of the sweep is its last
    assert p.seconds_left() == pytest.approx(10.0 * (400 - 206))
    p.expect(5, cached=5)                        # all cached: no new pace
    assert p.seconds_left() == pytest.approx(10.0 * (400 - 206))
