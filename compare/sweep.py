"""Sweeps: many (engine, case) points, cached on disk, on a process pool or a Dask cluster.

Each finished point is written at once to the cache (one JSON file per point, atomic), keyed by
the engine's key (name, options, version and source hash) and the case, so an interrupted sweep
resumes without recomputing and loses nothing.  A point whose engine fails is recorded with its
reason and the sweep goes on; a transient failure (boomdeploy.result.Failure: an exception, a
wall-clock limit) is reported but not cached, so the next run tries it again.
"""
from __future__ import annotations

import hashlib
import json
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path

from ..case import Case, ParameterError
from ..result import QUANTITIES, Failure
from .engines import Engine, safe_run
from .files import atomic_write


@dataclass(frozen=True)
class Point:
    engine: Engine
    case: Case

    @property
    def key(self) -> str:
        text = json.dumps({"engine": self.engine.key, "case": self.case.as_dict()}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:24]


def row(point: Point) -> dict:
    """The flat record of one point: case, engine, result scalars with their error bars
    (``<q>_err``, None where not estimated), the warnings' kinds, and the full summary."""
    s = safe_run(point.engine, point.case).summary()
    errors = s["errors"] or {}
    flat = {f"{q}_err": errors.get(q) for q in QUANTITIES}
    kinds = ";".join(sorted({w["kind"] for w in s["warnings"]}))
    return {**point.case.as_dict(), "model": point.engine.name, "engine_key": point.engine.key,
            **{k: v for k, v in s.items() if k not in ("case", "model")}, **flat, "warning_kinds": kinds}


def _run_chunk(items: list[tuple[str, Point]]) -> list[tuple[str, dict]]:
    return [(key, row(p)) for key, p in items]


@dataclass(frozen=True)
class SweepResult:
    rows: list[dict]        # in the order of the points
    computed: int           # how many were computed (not read from the cache)

    @property
    def failures(self) -> list[dict]:
        """Points that did not lock up (failed or no-lockup), with their reasons."""
        return [r for r in self.rows if r["status"] != "locked"]


def sweep(engines: list[Engine], cases: list[Case], *, cache_dir: str | os.PathLike | None = None,
          workers: int | None = None, scheduler: str | None = None, progress: bool = True,
          chunk: int | None = None) -> SweepResult:
    """Every engine on every case.  workers: processes of a local pool (default: all cores; 1
    runs in this process); scheduler: the address of a Dask distributed scheduler instead."""
    points = [Point(e, c) for c in cases for e in engines]
    keys = [p.key for p in points]                 # a hash each: computed once
    cache = Path(cache_dir) if cache_dir is not None else None
    done: dict[str, dict] = {}
    if cache is not None:
        for key in keys:
            f = cache / f"{key}.json"
            if f.exists():
                done[key] = json.loads(f.read_text())
    todo = list({key: p for key, p in zip(keys, points) if key not in done}.items())
    workers = (os.cpu_count() or 1) if workers is None else int(workers)
    if workers < 1:
        raise ParameterError(f"workers must be >= 1, got {workers}")
    size = chunk or max(1, min(64, len(todo) // (32 * workers)))   # ~32 chunks a worker: a short tail
    n_chunks = -(-len(todo) // size)
    # strided, not contiguous: neighbouring points cost alike (small k is slow), so this balances
    chunks = [todo[i::n_chunks] for i in range(n_chunks)]

    def record(pairs):
        for key, r in pairs:
            done[key] = r
            if cache is not None and not (r.get("failure") and Failure(r["failure"]).transient):
                atomic_write(cache / f"{key}.json", json.dumps(r))
        bar.update(len(pairs))

    from tqdm.auto import tqdm       # here, not at import: notebooks that never show a bar stay quiet

    with tqdm(total=len(points), initial=len(points) - len(todo), disable=not progress,
              desc="sweep", unit="run") as bar:
        if scheduler is not None:
            from dask.distributed import Client, as_completed as dask_completed

            with Client(scheduler) as client:
                futures = [client.submit(_run_chunk, c, pure=False) for c in chunks]
                for fut in dask_completed(futures):
                    record(fut.result())
        elif workers == 1 or len(chunks) <= 1:
            for c in chunks:
                record(_run_chunk(c))
        else:
            with ProcessPoolExecutor(max_workers=workers) as pool:
                for fut in as_completed([pool.submit(_run_chunk, c) for c in chunks]):
                    record(fut.result())
    return SweepResult(rows=[done[key] for key in keys], computed=len(todo))
