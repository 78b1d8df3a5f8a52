"""Sweeps: many (engine, case) points, cached on disk, on a process pool or a Dask cluster.

A sweep returns one typed record per point (``SweepResult.records``, compare/records.py); the
flat rows (``SweepResult.rows``) are for the CSV tables and the cache's entries.

Each finished point is written at once to the cache (compare.cache: one checked JSON file per
point, atomic), by the process that computed it, keyed by the engine's key (name, options,
version and source hash) and the case, so an interrupted sweep resumes without recomputing and
loses nothing.  A point whose engine fails is recorded with its reason and the sweep goes on; a
transient failure (boomdeploy.result.Failure: an exception, a wall-clock limit) is reported but
not cached, so the next run tries it again.

Ctrl-C is an interrupt, never a failure: it ends the sweep at once (pool workers ignore SIGINT
and are killed by the parent), and what finished before it is in the cache.  Workers end with
their parent however it dies (``_worker_init``).

On a Dask scheduler (``_on_dask``) the client stores each row as it arrives.  A scheduler with no
worker connected, at the start or later, is reported at once (a NoWorkerWarning naming it); if
none joins within ``worker-wait`` seconds the sweep stops with a TimeoutError, and a lost
scheduler stops it with an OSError, the finished points in the cache either way.
"""
from __future__ import annotations

import hashlib
import ipaddress
import json
import logging
import math
import os
import re
import signal
import sys
import threading
import time
import warnings
from collections.abc import Iterator
from concurrent.futures import CancelledError, ProcessPoolExecutor, as_completed
from contextlib import contextmanager, nullcontext
from dataclasses import dataclass

from ..case import Case, ParameterError
from .cache import Cache
from ..cost import check_allow, check_count, check_sample, check_workers
from .engines import Engine, check_points, point_costs, safe_run
from .progress import Progress, counting
from .engines import engine_version
from .records import EngineId, SweepRecord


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


def record(point: Point) -> SweepRecord:
    """The record of one point: its engine run on its case (``engines.safe_run``: a failure is a
    record with its reason, never an exception)."""
    return SweepRecord.of(safe_run(point.engine, point.case), EngineId.of(point.engine))


def row(point: Point) -> dict:
    """The flat row of one point (``SweepRecord.row``): case, engine, result scalars with their
    error bars (``<q>_err``, None where not estimated), the warnings' kinds, and the full summary."""
    return record(point).row()


def _run_chunk(items: list[tuple[str, Point]], cache: Cache | None = None) -> list[tuple[str, SweepRecord]]:
    """Records of the points; each one stored in ``cache`` (if given) as soon as it is computed."""
    out = []
    for key, p in items:
        r = record(p)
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
        kill_workers(pool)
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
        kill_workers(pool)
        raise
    pool.shutdown()


def kill_workers(pool: ProcessPoolExecutor) -> None:
    """End a pool at once: kill its workers (shutdown would wait for their chunks; Python 3.14
    has ProcessPoolExecutor.kill_workers for this), then drop the queued chunks."""
    for proc in list((pool._processes or {}).values()):
        proc.kill()
    pool.shutdown(wait=False, cancel_futures=True)


WORKER_WAIT = 300.0
"""Seconds a Dask sweep goes on with no worker connected before it stops: long enough for workers
started by hand after the sweep, or granted by a batch queue within minutes; a queue slower than
that sets dask's config ``boomdeploy.worker-wait`` (env DASK_BOOMDEPLOY__WORKER_WAIT, inf for ever)."""

POLL = 1.0
"""Seconds between the Dask sweep's looks at its scheduler's workers (one small request each)."""


_HOST = re.compile(r"[A-Za-z0-9]([A-Za-z0-9._-]*[A-Za-z0-9])?")   # a DNS name (RFC 1123), or IPv4


def _is_ip(host: str) -> bool:
    try:
        ipaddress.ip_address(host)
    except ValueError:
        return False
    return True


@contextmanager
def _logging_off(name: str) -> Iterator[None]:
    log = logging.getLogger(name)
    before, log.disabled = log.disabled, True
    try:
        yield
    finally:
        log.disabled = before


class NoWorkerWarning(UserWarning):
    """A Dask sweep's scheduler has no worker connected: nothing runs until one joins."""


def check_scheduler(name: str, address) -> str:
    """The address of a Dask scheduler as dask.distributed reads it, ``[scheme://]host:port``
    (tcp when no scheme; port 1..65535), else a ParameterError naming ``name``.  Only its form:
    whether a scheduler answers there is known when the sweep connects."""
    try:
        from distributed.comm import registry
        from distributed.comm.addressing import get_address_host_port, parse_address
    except ImportError:
        raise ParameterError(f"{name}: a Dask scheduler needs dask.distributed "
                             "(pip install 'boomdeploy[dask]')") from None
    if not isinstance(address, str):
        raise ParameterError(f"{name} must be an address string, got {type(address).__name__}")
    form = "an address of the form [tcp://]host:port"
    try:
        scheme, _ = parse_address(address, strict=False)
    except ValueError as err:
        raise ParameterError(f"{name} {address!r} is not {form}: {err}") from None
    if scheme not in registry.backends:
        raise ParameterError(f"{name} {address!r}: unknown scheme {scheme!r} (known: "
                             f"{', '.join(sorted(registry.backends))})")
    if scheme == "inproc":              # a scheduler in this process (LocalCluster(processes=False))
        if address.split("/")[3:4] != [str(os.getpid())]:
            raise ParameterError(f"{name} {address!r}: an inproc address is of a scheduler in the same process "
                                 f"(inproc://HOST/{os.getpid()}/N)")
        return address
    try:
        host, port = get_address_host_port(address)
    except ValueError as err:
        raise ParameterError(f"{name} {address!r} is not {form}: {err}") from None
    if not _HOST.fullmatch(host) and not _is_ip(host):
        raise ParameterError(f"{name} {address!r} is not {form}: {host!r} is no host name or IP address")
    if not 1 <= port <= 65535:
        raise ParameterError(f"{name} {address!r}: port {port} is not in 1..65535")
    return address


def _worker_wait(seconds) -> float:
    """worker_wait, or dask's config ``boomdeploy.worker-wait``, or WORKER_WAIT; >= 0 seconds."""
    import dask
    from dask.utils import parse_timedelta

    given = seconds is not None
    value = seconds if given else dask.config.get("boomdeploy.worker-wait", WORKER_WAIT)
    name = "worker_wait" if given else "boomdeploy.worker-wait (dask config, DASK_BOOMDEPLOY__WORKER_WAIT)"
    try:
        value = math.inf if value in ("inf", math.inf) else float(parse_timedelta(value, default="seconds"))
    except (TypeError, ValueError, KeyError, AttributeError):      # what parse_timedelta raises on a non-time
        raise ParameterError(f"{name} must be seconds (e.g. 300, '5m' or inf), got {value!r}") from None
    if not value >= 0:
        raise ParameterError(f"{name} must be >= 0 seconds, got {value!r}")
    return value


def _on_dask(address: str, chunks, cache: Cache | None, record, worker_wait: float) -> None:
    """The chunks on a Dask scheduler, each chunk's records stored (its workers may not see the cache)
    and recorded as it arrives.  A scheduler that cannot be reached, or stops answering, within
    dask's connect time-out (``distributed.comm.timeouts.connect``, 30 s by default) or that goes
    away is an OSError; one with no worker for ``worker_wait`` seconds (warned at once) a TimeoutError."""
    from distributed import Client, wait

    import dask
    from dask.utils import parse_timedelta

    kept = f"in the cache {cache.folder}" if cache is not None else "lost: no cache"
    answer = parse_timedelta(dask.config.get("distributed.comm.timeouts.connect"), default="seconds")
    try:
        client = Client(address)
    except OSError as err:
        raise OSError(f"no Dask scheduler answers at {address} ({err}); nothing was computed") from None
    try:
        pending = {client.submit(_run_chunk, c, pure=False) for c in chunks}
        computed, alone_since = 0, None

        def stopped(why: str) -> str:
            return f"{why}: stopped; the {computed} points computed before are {kept}"

        while pending:
            try:
                workers = len(client.nthreads(callback_timeout=answer)) if client.status == "running" else None
            except TimeoutError:            # the scheduler's process stopped or stuck, its connection open
                raise OSError(stopped(f"the Dask scheduler {address} did not answer for {answer:g} s")) from None
            except OSError:
                workers = None
            if workers is None:
                raise OSError(stopped(f"lost the Dask scheduler {address}"))
            if workers:
                alone_since = None
            elif alone_since is None:
                alone_since = time.monotonic()
                warnings.warn(f"no worker is connected to the Dask scheduler {address}: waiting "
                              f"{worker_wait:g} s for one, then stopping", NoWorkerWarning, stacklevel=3)
            elif time.monotonic() - alone_since > worker_wait:
                raise TimeoutError(stopped(f"no worker connected to the Dask scheduler {address} "
                                           f"for {worker_wait:g} s"))
            try:
                done, pending = wait(pending, timeout=POLL, return_when="FIRST_COMPLETED")
            except TimeoutError:
                continue
            except CancelledError:      # dask cancels every future when the scheduler goes away
                raise OSError(stopped(f"lost the Dask scheduler {address} (its tasks were cancelled)")) from None
            for fut in done:
                pairs = fut.result()
                if cache is not None:
                    for key, r in pairs:
                        cache.store(key, r)
                computed += len(pairs)
                record(pairs)
    finally:
        # after a lost scheduler dask logs its cancelled reconnection as a traceback: said above in one line
        with _logging_off("distributed.client") if client.status != "running" else nullcontext():
            client.close()


@dataclass(frozen=True)
class SweepResult:
    records: list[SweepRecord]      # in the order of the points
    computed: int                   # how many distinct points were computed
    cached: int = 0                 # how many distinct points were read from the cache

    @property
    def rows(self) -> list[dict]:
        """The records as flat rows (``SweepRecord.row``), for a CSV table or a JSON file."""
        return [r.row() for r in self.records]

    @property
    def repeated(self) -> int:
        """Records that repeat a point given earlier in the same sweep (not computed twice)."""
        return len(self.records) - self.computed - self.cached

    @property
    def failed(self) -> list[SweepRecord]:
        """Points that did not lock up (failed or no-lockup), with their reasons."""
        return [r for r in self.records if not r.locked]

    @property
    def failures(self) -> list[dict]:
        """``failed`` as flat rows."""
        return [r.row() for r in self.failed]  # deprecated alias, issue 23

    def to_frame(self):
        """The rows as a pandas DataFrame (the ``frames`` extra)."""
        from .match import to_frame

        return to_frame(self.rows)


def sweep(engines: list[Engine], cases: list[Case], *, cache_dir: str | os.PathLike | None = None,
          workers: int | None = None, scheduler: str | None = None, progress: Progress | bool = True,
          chunk: int | None = None, refresh: bool = False,
          pool: ProcessPoolExecutor | None = None, worker_wait: float | None = None,
          allow_expensive: bool = False) -> SweepResult:
    """Every engine on every case.  workers: processes of a local pool (default: all cores; 1
    runs in this process); pool: a pool of ``workers`` processes to use instead of a new one (a
    job of many sweeps keeps one: its workers load each compiled level once, not once a sweep;
    its owner ends it, also on an error); scheduler: the address of a Dask distributed scheduler instead
    (``check_scheduler``); worker_wait: seconds it may go on with no worker connected before it stops
    (default: dask's config ``boomdeploy.worker-wait``, else WORKER_WAIT; inf: for ever); refresh: compute every point again (the cache is written, not read); progress: a Progress
    whose current stage counts these points (compare/progress.py), True for a display of this
    sweep alone, False for none.  Before the first point: each engine's optional ``check(case)``,
    the cost guard over the points still to compute (boomdeploy.cost; ``allow_expensive`` lifts
    its budgets) and the cache folder's writability, so a sweep that cannot finish does not start."""
    check_count("the sweep", len(engines) * len(cases), allow_expensive)
    points = [Point(e, c) for c in cases for e in engines]
    # a command far over the budget is refused from a sample before a million keys are hashed
    check_sample([(p.engine, p.case) for p in points], point_costs, allow_expensive=allow_expensive,
                 command="the sweep")
    keys = [p.key for p in points]                 # a hash each: computed once
    unique = dict(zip(keys, points))
    workers = (os.cpu_count() or 1) if workers is None else check_workers("workers", workers)
    check_allow(allow_expensive)
    if scheduler is not None:
        check_scheduler("scheduler", scheduler)
        worker_wait = _worker_wait(worker_wait)
    cache = Cache.open(cache_dir) if cache_dir is not None else None
    done: dict[str, SweepRecord] = {}
    if cache is not None and not refresh:
        ids = {id(e): EngineId.of(e) for e in engines}      # a version each: derived once an engine
        for key, p in unique.items():
            r = cache.record(key, ids[id(p.engine)], p.case)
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
            _on_dask(scheduler, chunks, cache, record, worker_wait)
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
            chunks = [c for c in [chunks[0][1:], *chunks[1:]] if c]
            # no more processes than chunks: a pool forks all its workers at once (--workers 100000)
            with owned_pool(min(workers, len(chunks))) as own:   # Ctrl-C, a broken worker: ends now
                for fut in as_completed([own.submit(_run_chunk, c, cache) for c in chunks]):
                    record(fut.result())
    return SweepResult(records=[done[key] for key in keys], computed=len(todo), cached=cached)
