"""Progress of long work: one display for a whole job, stage by stage.

    progress = Progress(stages=3)
    progress.stage("figs 5-6: deployments")    # ends the previous stage, starts this one
    progress.reserve(980)                      # what its sweeps will bring, when known beforehand
    progress.expect(784, cached=196)           # a sweep: 784 points, 196 already done (of the 980)
    progress.update(8)                         # 8 points computed
    progress.stage("map", open_ended=True)     # its sweeps depend on each other's results:
    progress.detail("exudyn: bisection 2 of 6")  # the total is what is known so far ("120/480+")
    progress.finish()                          # ends the last stage

A sweep given a Progress adds its points to the current stage (compare.sweep), so ``reproduce``,
which runs many sweeps, shows one labelled line per stage instead of one bar per sweep.  The line
says which stage runs, how many of its points are done of all, the time spent and the time left.

The time left comes from the stage's own measured rate only: the time its latest quarter of
computed points took, up to now, counted in the sweep that runs (``expect``: its engines set the
pace, cheap reduced or costly Exudyn runs) once it has measured one, else in the whole stage from
its first computed point (whose wait holds the start-up; cached points cost nothing).  Counting
up to now, not up to the last point, makes the estimate grow while a slow run takes longer than
the rate says, instead of sticking until it ends.  Until the stage has measured a rate (one point
after its first) the line says "estimating".

On a terminal the line is redrawn in place; elsewhere (a log file, CI, a notebook) plain lines
are written: one when a stage ends and at most one every ``interval`` seconds while it runs.  A
ticker thread redraws the line every ``redraw`` (terminal) or ``interval`` seconds while a stage
runs, so that time and estimate move during a long run (a period of 0, every event shown, needs
none).  ``clock`` (default ``time.monotonic``) is what the times are read from.
``enabled=False`` writes nothing (the CLI's ``-q``).
"""
from __future__ import annotations

import contextlib
import shutil
import sys
import threading
import time
from dataclasses import dataclass, field
from typing import Callable, Iterator, TextIO

WINDOW = 4          # the rate is that of the latest 1/WINDOW of a stage's measured points


def _duration(seconds: float) -> str:
    s = int(round(seconds))
    return f"{s} s" if s < 60 else f"{s // 60} min {s % 60:02d} s"


@dataclass
class Progress:
    """One display for a job of ``stages`` stages (0: not known) on ``stream`` (default stderr)."""

    stages: int = 0
    enabled: bool = True
    stream: TextIO | None = None
    interval: float = 10.0          # s between plain lines (not a terminal)
    redraw: float = 0.2             # s between redraws on a terminal
    clock: Callable[[], float] | None = None     # None: time.monotonic
    _name: str | None = field(default=None, init=False)
    _index: int = field(default=0, init=False)
    _total: int = field(default=0, init=False)
    _reserved: int = field(default=0, init=False)       # of _total: points no sweep has brought yet
    _open: bool = field(default=False, init=False)      # more points than _total may come
    _detail: str = field(default="", init=False)
    _done: int = field(default=0, init=False)
    _computed: int = field(default=0, init=False)
    _t0: float = field(default=0.0, init=False)
    _events: list = field(default_factory=list, init=False)   # (time, points computed) of each update
    _sweep: list = field(default_factory=list, init=False)    # the same for the current sweep, from its start
    _shown: float = field(default=0.0, init=False)
    _lock: threading.RLock = field(default_factory=threading.RLock, init=False, repr=False)
    _stop: threading.Event | None = field(default=None, init=False, repr=False)
    _ticker: threading.Thread | None = field(default=None, init=False, repr=False)

    def _now(self) -> float:
        return (self.clock or time.monotonic)()

    @property
    def _out(self) -> TextIO:
        return self.stream if self.stream is not None else sys.stderr

    @property
    def _tty(self) -> bool:
        return bool(getattr(self._out, "isatty", lambda: False)())

    def stage(self, name: str, open_ended: bool = False) -> None:
        """End the current stage (if any) and start the next one, called ``name``.  open_ended: its
        sweeps are not known beforehand (each depends on the last one's results), so the total
        shown is the points known so far, marked "+"."""
        self.finish()
        self._name, self._index, self._open, self._detail = name, self._index + 1, open_ended, ""
        self._total = self._done = self._computed = self._reserved = 0
        self._events, self._sweep = [], []
        self._t0 = self._shown = self._now()
        self._show(final=False, force=True)
        self._start_ticker()

    def reserve(self, total: int) -> None:
        """The current stage's sweeps will bring ``total`` points: count them in its total now,
        so that it does not grow sweep by sweep."""
        self._total += total
        self._reserved += total

    def detail(self, text: str) -> None:
        """What part of the current stage runs now (shown after its name, at the next line)."""
        self._detail = text
        self._show(final=False, force=False)

    def expect(self, total: int, cached: int = 0) -> None:
        """The current stage has ``total`` more points, ``cached`` of them already done; the
        reserved points are taken first."""
        if total > cached:      # a sweep to compute: its pace is measured from now (after the stage's start-up)
            self._sweep = [(self._now(), self._computed)] if self._computed else []
        taken = min(total, self._reserved)
        self._reserved -= taken
        self._total += total - taken
        self._done += cached
        self._show(final=False, force=False)

    def update(self, n: int = 1) -> None:
        """``n`` more points of the current stage computed."""
        with self._lock:
            self._done += n
            self._computed += n
            self._events.append((self._now(), self._computed))
            self._sweep.append(self._events[-1])
        self._show(final=False, force=False)

    def tick(self) -> None:
        """Redraw the line if its period has passed (what the ticker thread calls)."""
        self._show(final=False, force=False)

    def seconds_left(self) -> float | None:
        """The current stage's estimated time left for its known points, from its own measured
        rate (see the module's docstring); None while it has measured none (one point after its
        first)."""
        for events in (self._sweep, self._events):
            per_point = self._per_point(events)
            if per_point is not None:
                return per_point * (self._total - self._done)
        return None

    def _per_point(self, ev) -> float | None:
        """Seconds a point over the latest 1/WINDOW of the points of ``ev``, up to now; None if
        ``ev`` measured no point after its first event."""
        if len(ev) < 2:
            return None
        t_end, n_end = ev[-1]
        want = max(1, (n_end - ev[0][1]) // WINDOW)
        j = len(ev) - 2
        while j > 0 and n_end - ev[j][1] < want:
            j -= 1
        t_start, n_start = ev[j]
        if n_end == n_start:        # only empty updates since the first
            return None
        return (self._now() - t_start) / (n_end - n_start)

    def finish(self, stopped: bool = False) -> None:
        """End the current stage with its summary line (``stopped``: by an error or Ctrl-C)."""
        self._stop_ticker()
        if self._name is not None:
            self._show(final=True, force=True, stopped=stopped)
            self._name = None

    def _period(self) -> float:
        return self.redraw if self._tty else self.interval

    def _start_ticker(self) -> None:
        if not self.enabled or self._period() <= 0:
            return
        self._stop = stop = threading.Event()

        def run():
            while not stop.wait(self._period()):
                self.tick()

        self._ticker = threading.Thread(target=run, name="progress-ticker", daemon=True)
        self._ticker.start()

    def _stop_ticker(self) -> None:
        if self._ticker is not None:
            self._stop.set()
            self._ticker.join()
            self._ticker = None

    def line(self, final: bool, stopped: bool = False) -> str:
        """The text shown for the current stage."""
        head = f"[{self._index}/{self.stages}]" if self.stages else f"[{self._index}]"
        elapsed = self._now() - self._t0
        text = f"{head} {self._name}" + (f" ({self._detail})" if self._detail and not final else "")
        if stopped:
            runs = f"{self._done}/{self._total} runs, " if self._total else ""
            return f"{text}: stopped after {runs}{_duration(elapsed)}"
        if final:
            cached = self._done - self._computed
            runs = f"{self._done} runs ({cached} cached), " if cached else f"{self._done} runs, "
            return f"{text}: {runs if self._total else ''}done in {_duration(elapsed)}"
        if not self._total:
            return text
        seconds = self.seconds_left()
        eta = "" if self._total == self._done else ", estimating" if seconds is None else \
            f", ~{_duration(seconds)} left" + (" of these" if self._open else "")
        return f"{text}: {self._done}/{self._total}{'+' if self._open else ''} runs, {_duration(elapsed)}{eta}"

    def _show(self, final: bool, force: bool, stopped: bool = False) -> None:
        with self._lock:        # the ticker thread draws too
            if not self.enabled or self._name is None:
                return
            now = self._now()
            tty = self._tty
            if not force and now - self._shown < self._period():
                return
            self._shown = now
            text = self.line(final, stopped)
            if tty:     # one line, cut to the terminal's width: a wrapped line cannot be redrawn with \r
                text = text[:shutil.get_terminal_size().columns - 1]
                self._out.write(f"\r{text}\x1b[K" + ("\n" if final else ""))
            elif final or self._total:
                self._out.write(text + "\n")
            self._out.flush()

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, exc_type, *exc) -> None:
        self.finish(stopped=exc_type is not None)


@contextlib.contextmanager
def counting(progress: Progress | bool, name: str, total: int, cached: int = 0) -> Iterator[Progress]:
    """The Progress that counts ``total`` points (``cached`` of them done): the caller's, in its
    current stage; or for True (False), a display (none) of its own, one stage ``name`` ended on exit."""
    own = not isinstance(progress, Progress)
    bar = Progress(enabled=bool(progress)) if own else progress
    if own:
        bar.stage(name)
    bar.expect(total, cached)
    if not own:
        yield bar
        return
    with bar:
        yield bar
