"""Where a reproduce run writes and how it computes: its sweeps (cached under the output folder,
compare.sweep), its whole deployments (histories, pickled beside them), its figures (drawn in the
run's process pool, each only when its data changed) and its tables.  The typed records' helpers
``by_k`` and ``value`` are what every stage reads the sweeps through."""
from __future__ import annotations

import hashlib
import math
import os
import pickle
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path

from ...provenance import stamp
from ..engines import safe_run
from ..files import atomic_write, write_table
from ..progress import Progress
from ..records import SweepRecord
from ..sweep import Point, kill_workers, start_pool, sweep
from .plan import Plan, plan_meta


@dataclass
class Run:
    """Where the outputs go and how the sweeps run."""

    out: Path
    plan: Plan
    workers: int | None = None
    progress: Progress = field(default_factory=lambda: Progress(enabled=False))
    files: list = field(default_factory=list)
    figures: list = field(default_factory=list)     # queued: (name, drawing), see ``save``
    _pool: ProcessPoolExecutor | None = field(default=None, init=False, repr=False)

    @property
    def n_workers(self) -> int:
        return self.workers or os.cpu_count() or 1

    @property
    def pool(self) -> ProcessPoolExecutor | None:
        """The run's process pool (None with one worker), made on first use and kept for all its
        sweeps, histories and figures: each worker loads a compiled level (numba's cache, ~0.4 s)
        or a library once in the run, not once a sweep (the threshold map's bisection rounds are
        ~50 sweeps)."""
        if self._pool is None and self.n_workers > 1:
            self._pool = start_pool(self.n_workers)
        return self._pool

    def __enter__(self):
        return self

    def __exit__(self, kind, *_):
        """End the pool: at once on an error or Ctrl-C (the finished points are in the cache)."""
        if self._pool is not None:
            if kind is None:
                self._pool.shutdown()
            else:
                kill_workers(self._pool)
            self._pool = None

    def sweep(self, engines, cases) -> list[SweepRecord]:
        """The records of a cached sweep, counted in the current stage of the run's progress; the plan is
        the project's own and fixed (its cost is measured in docs/reproduce.md), so the cost guard,
        which keeps a user's grid from starting work they did not mean, is lifted."""
        return sweep(engines, cases, cache_dir=self.out / "cache", workers=self.n_workers,
                     progress=self.progress, pool=self.pool, allow_expensive=True).records

    def deployments(self, pairs) -> list:
        """Whole Deployments (histories included) of (engine, case) pairs, for the figures that plot
        histories: computed in the pool, kept pickled in cache/runs/ under the sweep's point key (a
        file that does not load is computed again)."""
        folder = self.out / "cache" / "runs"
        folder.mkdir(parents=True, exist_ok=True)
        points = [Point(e, c) for e, c in pairs]
        got = {}
        for p in points:
            try:
                got[p.key] = pickle.loads((folder / f"{p.key}.pkl").read_bytes())
            except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ValueError):
                pass
        todo = list({p.key: p for p in points if p.key not in got}.values())
        if todo and self.pool is not None:
            results = list(self.pool.map(_deployment, todo))
        else:
            results = [_deployment(p) for p in todo]
        for p, r in zip(todo, results):
            atomic_write(folder / f"{p.key}.pkl", pickle.dumps(r))
            got[p.key] = r
        return [got[p.key] for p in points]

    def save(self, draw, name: str, caption: str):
        """Queue a figure: ``draw()`` (a partial of a compare.figures function) makes it; ``render``
        draws the queue in the pool."""
        self.figures.append((name, draw))
        self.files.append(("figure", name, caption))

    def render(self):
        """Write the queued figures (PNG and PDF) in a process pool, each one only when its drawing
        (function and data, pickled, with the source's hash) differs from the one that made the files
        there (its digest beside them in cache/figures/): a warm rerun draws none."""
        folder = self.out / "cache" / "figures"
        folder.mkdir(parents=True, exist_ok=True)
        source = stamp()["source"]
        todo = []
        for name, draw in self.figures:
            digest = hashlib.sha256(pickle.dumps((source, draw))).hexdigest()
            made = folder / f"{name}.sha256"
            if not (made.exists() and made.read_text() == digest and
                    all((self.out / f"{name}.{ext}").exists() for ext in ("png", "pdf"))):
                todo.append((self.out, name, draw, digest))
        self.figures = []
        if todo and self.pool is not None:
            for fut in as_completed([self.pool.submit(_render, *job) for job in todo]):
                fut.result()
        else:
            for job in todo:
                _render(*job)

    def table(self, rows, name: str, caption: str, meta: dict):
        for ext in ("csv", "md"):
            write_table(self.out / f"{name}.{ext}", rows, {"plan": plan_meta(self.plan), **meta}, caption)
        self.files.append(("table", name, caption))


def _deployment(point: Point):
    return safe_run(point.engine, point.case)


def _render(out: Path, name: str, draw, digest: str) -> None:
    """Draw one figure into ``out`` (PNG and PDF), then record the digest of its drawing.  The
    figure is a plain matplotlib Figure (compare.figures): no pyplot, no backend, nothing to close."""
    fig = draw()
    for ext in ("png", "pdf"):
        fig.savefig(out / f"{name}.{ext}", dpi=150, bbox_inches="tight",
                    metadata={"Creator": f"boomdeploy {stamp()['boomdeploy']}"})
    atomic_write(out / "cache" / "figures" / f"{name}.sha256", digest)


def by_k(records, model: str) -> dict[float, SweepRecord]:
    """{k: record} of one engine's records."""
    return {r.case.k: r for r in records if r.engine.name == model}


def value(record: SweepRecord | None, q: str) -> float:
    """Quantity ``q`` of a record that locked; nan for a point that did not, or is absent."""
    return math.nan if record is None else record.value(q)
