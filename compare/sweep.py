"""Sweeps: many (engine, case) points, cached on disk, on a process pool or a Dask cluster.

Each finished point is written at once to the cache (compare.cache: one checked JSON file per
point, atomic), by the process that computed it, keyed by the engine's key (name, options,
version and source hash) and the case, so an interrupted sweep resumes without recomputing and
loses nothing.  A point whose engine fails is recorded with its reason and the sweep goes on; a
transient failure (boomdeploy.result.Failure: an exception, a wall-clock limit) is reported but
not cached, so the next run tries it again.

Ctrl-C is an interrupt, never a failure: it ends the sweep at once (pool workers ignore SIGINT
and are killed by the parent), and what finished before it is in the cache.  Workers end with
their parent however it dies (``_worker_init``).
"""
from __future__ import annotations

import hashlib
import json
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass

from ..case import Case, ParameterError
from ..result import QUANTITIES
from .cache import Cache
from ..cost import check_allow, check_sample
from .engines import Engine, check_points, point_costs, safe_run
from .progress import Progress, counting
from .plugins import engine_version


@dataclass(frozen=True)
class Point:
    engine: Engine
    case: Case

    @property
    def key(self) -> str:
        # the version too: an engine object's own key may not carry it (engine_version derives one)
        text = json.dumps({"engine": self.engine.key, "version": engine_version(self.engine),
                           "case": self.case.as_dict()}, sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()[:24]


def row(point: Point) -> dict:
    """The flat record of one point: case, engine, result scalars with their error bars
    (``<q>_err``, None where not estimated), the warnings' kinds, and the full summary."""
    s = safe_run(point.engine, point.case).summary()
    errors = s["errors"] or {}
    flat = {f"{q}_err": errors.get(q) for q in QUANTITIES}
    kinds = ";".join(sorted({w["kind"] for w in s["warnings"]}))
    return {**point.case.as_dict(), "model": point.engine.name, "engine_version": engine_version(point.engine),
            "engine_key": point.engine.key,
            **{k: v for k, v in s.items() if k not in ("case", "model")}, **flat, "warning_kinds": kinds}


def _run_chunk(items: list[tuple[str, Point]], cache: Cache | None = None) -> list[tuple[str, dict]]:
    """Rows of the points; each one stored in ``cache`` (if given) as soon as it is computed."""
    out = []
    for key, p in items:
        r = row(p)
        if cache is not None:
            cache.store(key, r)
        out.append((key, r))
    return out


def _worker_init(parent: int) -> None:
    """Pool worker start: leave Ctrl-C to the parent (the terminal sends SIGINT to the whole
    process group; the parent kills the workers), and die with the parent, even by SIGKILL: on
    Linux the kernel sends SIGKILL when the parent exits (prctl PR_SET_PDEATHSIG), elsewhere a
    thread watches the parent's pid."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    told = False
    if sys.platform.startswith("linux"):
        import ctypes

        PR_SET_PDEATHSIG = 1          # <linux/prctl.h>
        told = ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0) == 0
    if not told:
        def watch():
            while os.getppid() == parent:
                time.sleep(0.5)
            os._exit(1)

        threading.Thread(target=watch, daemon=True).start()
    if os.getppid() != parent:        # the parent died before the kernel was told
        os._exit(1)


def start_pool(workers: int) -> ProcessPoolExecutor:
    """A process pool (workers: ``_worker_init``) whose workers are started now, with SIGINT
    blocked while they are forked.  A Ctrl-C that lands inside os.fork is raised in the fork
    handlers, where Python only prints "Exception ignored in: _releaseLock", and the sweep went on
    to its end with exit 0 (seen when the first point ran in the parent and the pool started just
    after it).  Blocked, it waits; if it came, the workers are killed and KeyboardInterrupt raised."""
    block = threading.current_thread() is threading.main_thread() and hasattr(signal, "pthread_sigmask")
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT}) if block else None
    interrupted = False
    try:
        pool = ProcessPoolExecutor(max_workers=workers, initializer=_worker_init, initargs=(os.getpid(),))
        pool.submit(int).result()     # the first task starts the workers (all of them, with fork)
    finally:
        if block:
            if signal.SIGINT in signal.sigpending():
                signal.sigwait({signal.SIGINT})   # taken here, raised below once the workers are gone
                interrupted = True
            signal.pthread_sigmask(signal.SIG_SETMASK, old)
    if interrupted:
        _kill_workers(pool)
        raise KeyboardInterrupt
    return pool


@contextmanager
def owned_pool(workers: int) -> Iterator[ProcessPoolExecutor]:
    """``start_pool(workers)`` for one piece of work: shut down when it ends, its workers killed
    at once when it raises (Ctrl-C, a broken worker), so no running task is waited for."""
    pool = start_pool(workers)
    try:
        yield pool
    except BaseException:
        _kill_workers(pool)
        raise
    pool.shutdown()


def _kill_workers(pool: ProcessPoolExecutor) -> None:
    """End a pool at once: kill its workers (shutdown would wait for their chunks; Python 3.14
    has ProcessPoolExecutor.kill_workers for this), then drop the queued chunks."""
    for proc in list((pool._processes or {}).values()):
        proc.kill()
    pool.shutdown(wait=False, cancel_futures=True)


@dataclass(frozen=True)
class SweepResult:
    rows: list[dict]        # in the order of the points
    computed: int           # how many distinct points were computed
    cached: int = 0         # how many distinct points were read from the cache

    @property
    def repeated(self) -> int:
        """Rows that repeat a point given earlier in the same sweep (not computed twice)."""
        return len(self.rows) - self.computed - self.cached

    @property
    def failures(self) -> list[dict]:
        """Points that did not lock up (failed or no-lockup), with their reasons."""
        return [r for r in self.rows if r["status"] != "locked"]

    def to_frame(self):
        """The rows as a pandas DataFrame (the ``frames`` extra)."""
        from .match import to_frame

        return to_frame(self.rows)


def sweep(engines: list[Engine], cases: list[Case], *, cache_dir: str | os.PathLike | None = None,
          workers: int | None = None, scheduler: str | None = None, progress: Progress | bool = True,
          chunk: int | None = None, refresh: bool = False,
          pool: ProcessPoolExecutor | None = None, allow_expensive: bool = False) -> SweepResult:
    """Every engine on every case.  workers: processes of a local pool (default: all cores; 1
    runs in this process); pool: a pool of ``workers`` processes to use instead of a new one (a
    job of many sweeps keeps one: its workers load each compiled level once, not once a sweep;
    its owner ends it, also on an error); scheduler: the address of a Dask distributed scheduler instead;
    refresh: compute every point again (the cache is written, not read); progress: a Progress
    whose current stage counts these points (compare/progress.py), True for a display of this
    sweep alone, False for none.  Before the first point: each engine's optional ``check(case)``,
    the cost guard over the points still to compute (boomdeploy.cost; ``allow_expensive`` lifts
    its budgets) and the cache folder's writability, so a sweep that cannot finish does not start."""
    points = [Point(e, c) for c in cases for e in engines]
    # a command far over the budget is refused from a sample before a million keys are hashed
    check_sample([(p.engine, p.case) for p in points], point_costs, allow_expensive=allow_expensive,
                 command="the sweep")
    keys = [p.key for p in points]                 # a hash each: computed once
    unique = dict(zip(keys, points))
    workers = (os.cpu_count() or 1) if workers is None else int(workers)
    if workers < 1:
        raise ParameterError(f"workers must be >= 1, got {workers}")
    check_allow(allow_expensive)
    cache = Cache.open(cache_dir) if cache_dir is not None else None
    done: dict[str, dict] = {}
    if cache is not None and not refresh:
        for key, p in unique.items():
            r = cache.load(key, p.engine.key, p.case)
            if r is not None:
                done[key] = r
    cached = len(done)
    todo = [(key, p) for key, p in unique.items() if key not in done]
    check_points([(p.engine, p.case) for _, p in todo], allow_expensive=allow_expensive,
                 command="the sweep")
    size = chunk or max(1, min(64, len(todo) // (32 * workers)))   # ~32 chunks a worker: a short tail
    n_chunks = -(-len(todo) // size)
    # strided, not contiguous: neighbouring points cost alike (small k is slow), so this balances
    chunks = [todo[i::n_chunks] for i in range(n_chunks)]

    def record(pairs):
        for key, r in pairs:
            done[key] = r
        bar.update(len(pairs))

    with counting(progress, f"sweep of {', '.join(sorted({e.name for e in engines}))}", len(points),
                  cached=len(points) - len(todo)) as bar:
        if scheduler is not None:
            from dask.distributed import Client, as_completed as dask_completed

            with Client(scheduler) as client:   # its workers may not see the cache: stored here
                futures = [client.submit(_run_chunk, c, pure=False) for c in chunks]
                for fut in dask_completed(futures):
                    pairs = fut.result()
                    if cache is not None:
                        for key, r in pairs:
                            cache.store(key, r)
                    record(pairs)
        elif pool is not None and chunks:
            for fut in as_completed([pool.submit(_run_chunk, c, cache) for c in chunks]):
                record(fut.result())
        elif workers == 1 or len(chunks) <= 1:
            for c in chunks:
                record(_run_chunk(c, cache))
        else:
            # the first point here, before the pool: the workers are forked from this process, so
            # they inherit the engine's imports and loaded code (numba's compiled integrator, ~1.4 s a
            # cold process) instead of each loading them again, in every sweep
            record(_run_chunk(chunks[0][:1], cache))
            chunks[0] = chunks[0][1:]
            with owned_pool(workers) as own:    # Ctrl-C, a broken worker: ends now; stored points stay
                for fut in as_completed([own.submit(_run_chunk, c, cache) for c in chunks if c]):
                    record(fut.result())
    return SweepResult(rows=[done[key] for key in keys], computed=len(todo), cached=cached)
