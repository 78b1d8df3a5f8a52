"""The commands: each checks its inputs, calls the public API and prints; its return value is the
exit status (README, "Exit status")."""
from __future__ import annotations

import json
import math
import os
import sys
import threading

from ..case import Case, ParameterError, check_tau_max, positive
from .inputs import allowing, case_given, check_out, check_post_lock, grid, grid_number, items, read_engines
from .output import format_table, scenario_table
from .parser import FLAGS


EXIT = {"locked": 0, "no-lockup": 3, "failed": 4}
"""``run``'s exit status by the result's status (README, "Exit status")."""
NOT_CERTIFIED = 5
"""``certify``'s exit status when the engine does not pass (README, "Exit status")."""
PARTIAL = 6
"""``certify --cases``: every case given passes, but they are not the whole reference table, so
there is no certificate (README, "Exit status")."""

def do_run(args) -> int:
    case = Case(**case_given(args))
    check_post_lock(args.post_lock)
    if args.tau_max is not None:
        check_tau_max("tau_max", args.tau_max)
    from ..words import check_word

    try:
        check_word(args.model)              # an unknown word before the engines (and numpy) load
    except ParameterError as exc:
        raise ParameterError(f"argument --model: {exc}") from None
    from ..compare.engines import ExudynEngine, check_points, get_engine, safe_run
    from ..compare.engines import as_engine, describe

    if args.modes is not None and args.model != "ritz":
        raise ParameterError(f"--modes applies to --model ritz only, not to {args.model!r}")
    if args.model == "exudyn":
        tol = {name: getattr(args, name) for name in ("tol_tau_D", "tol_w_lock") if getattr(args, name) is not None}
        engine = ExudynEngine(args.n_el, args.dtau, args.post_lock, tau_max=args.tau_max,
                              allow_expensive=args.allow_expensive, **tol)
    else:
        given = [flag for flag, v in (("--n-el", args.n_el), ("--dtau", args.dtau), ("--tol-tau-D", args.tol_tau_D),
                                      ("--tol-w-lock", args.tol_w_lock)) if v is not None]
        if given:
            raise ParameterError(f"{', '.join(given)}: only for --model exudyn, not "
                                 f"{args.model!r}")
        try:
            engine = get_engine(args.model, post_lock_periods=args.post_lock)
            changes = {k: v for k, v in (("tau_max", args.tau_max), ("modes", args.modes)) if v is not None}
            if changes:
                engine = as_engine(engine, **changes)
        except ParameterError as exc:
            raise ParameterError(f"argument --model: {exc}") from None
        engine = allowing(engine, args.allow_expensive)
    check_points([(engine, case)], allow_expensive=args.allow_expensive, command="run")
    from ..compare.engines import ReducedEngine

    # a reduced level's compiled solve cannot hear Ctrl-C in this thread; Exudyn must stay in it (its
    # interrupt flag is the main thread's, and a C++ solve abandoned at exit aborts the process)
    work = lambda: safe_run(engine, case)          # noqa: E731
    result = _in_a_thread(work) if isinstance(engine, ReducedEngine) else work()
    summary = {**result.summary(), "engine": describe(engine)}
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(format_table(summary))
    return EXIT[summary["status"]]

def _in_a_thread(work):
    """``work()``, run in a daemon thread while this (main) thread waits in short joins, so that a
    Ctrl-C is heard at once even while the work is inside compiled code that never returns to
    Python (a reduced level's solve releases the GIL: reduced/integrate.py); the KeyboardInterrupt
    then ends the command with its one line and status 130, and the abandoned thread ends with the
    process.  (SIGINT's default action ended such a solve at once too, but silently.)"""
    done: list = []

    def target():
        try:
            done.append((True, work()))
        except BaseException as exc:      # handed to the main thread, which decides
            done.append((False, exc))

    thread = threading.Thread(target=target, daemon=True)
    thread.start()
    while thread.is_alive():
        thread.join(0.05)
    ok, value = done[0]
    if not ok:
        raise value
    return value

def do_simulate(args) -> int:
    from ..scenario import read

    sc = read(args.file)
    if args.every is not None:
        positive("--every", args.every)
        if not args.out:
            raise ParameterError("--every thins the histories written to --out: give --out DIR too")
    if args.out:
        from ..compare.files import check_folder

        check_folder("--out", args.out)
    from ..models.outputs import simulate_scenario   # Exudyn only once the command runs
    from ..scenario import ScenarioError, scenario_record, write_scenario

    shapes_at = () if args.shapes_at is None else tuple(grid_number("--shapes-at", x)
                                                        for x in items(args.shapes_at, "--shapes-at"))
    if shapes_at and not args.out:
        raise ParameterError("--shapes-at writes the shapes to --out: give --out DIR too")
    try:
        result = simulate_scenario(sc, shapes_at=shapes_at, allow_expensive=args.allow_expensive)
    except ScenarioError as err:    # found when the run starts (a law that failed, a step too long): its file too
        raise ParameterError(f"{args.file}: {err}") from None
    beyond = sum(t > result.t[-1] for t in shapes_at)
    shared = len(shapes_at) - beyond - len({s.t for s in result.shapes})
    if beyond:
        print(f"boomdeploy: note: {beyond} of the --shapes-at instants lie beyond the run's end at "
              f"t = {result.t[-1]:g}: no shape for them", file=sys.stderr)
    if shared > 0:
        print(f"boomdeploy: note: {shared} of the --shapes-at instants share their nearest solver step with "
              "another: one shape for each step", file=sys.stderr)
    # what made it: the scenario itself (its TOML table, so a lost or edited file does not lose
    # it) and the versions, in the printed JSON and in both files
    summary = scenario_record(result, args.nondimensional)
    if args.out:
        write_scenario(result, os.path.join(args.out, os.path.splitext(os.path.basename(args.file))[0]),
                       nondimensional=args.nondimensional, every=args.every,
                       label=f"simulate {os.path.basename(args.file)}")
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(scenario_table(summary, sc.name or args.file))
    return EXIT[summary["status"]]

def do_compare(args) -> int:
    check_post_lock(args.post_lock)
    case = Case(**case_given(args))         # the arguments first, then the file system (it loads compare/)
    if args.out:
        check_out(args.out)
    from ..compare import compare_case, write_table
    from ..compare.files import markdown_table, table_record
    from ..compare.engines import describe

    engines = read_engines(args.models, args.post_lock, args.allow_expensive)
    if len(engines) < 2:
        raise ParameterError("--models needs at least two models to compare")
    from ..compare.engines import check_points

    check_points([(e, case) for e in engines], allow_expensive=args.allow_expensive, command="compare")
    results, rows = compare_case(case, engines)
    names = [e.name for e in engines]
    if len(set(names)) < len(names):   # one engine with other options: the rows name the words typed
        import dataclasses

        words = items(args.models, "--models")
        rows = [dataclasses.replace(r, model=words[i + 1], against=words[0]) for i, r in enumerate(rows)]
        results = [dataclasses.replace(r, model=w) for r, w in zip(results, words)]
    meta = {"case": case.as_dict(), "reference": engines[0].name, "engines": [describe(e) for e in engines],
            "results": [{k: v for k, v in r.summary().items() if k not in ("case", "provenance", "info")}
                        for r in results]}
    if args.json:           # all of it, one object; the table alone otherwise (the rest is in --out's header)
        print(json.dumps(table_record(rows, meta), indent=2, allow_nan=False))
    else:
        print(markdown_table(rows), end="")
        for r in results:   # the table says "failed"; why, where the user reads it
            if not r.locked:
                print(f"{r.model}: {r.status.value}: {r.reason}")
    if args.out:
        write_table(args.out, rows, meta, f"Errors against {engines[0].name}")
    return 0

def do_sweep(args) -> int:
    from pathlib import Path

    check_post_lock(args.post_lock)
    vals = grid(args)
    base = case_given(args)
    if args.param in base:
        raise ParameterError(f"{FLAGS[args.param]} is swept by --param {args.param}: give its values in "
                             "--values/--logspace/--linspace only")
    if args.k is None and args.param != "k":
        raise ParameterError("argument --k: required unless --param k")
    if args.scheduler is not None and args.workers is not None:
        raise ParameterError("--workers: a Dask --scheduler runs on its own workers; give one of the two")
    if args.scheduler is not None:
        from ..compare.sweep import check_scheduler

        check_scheduler("--scheduler", args.scheduler)
    check_out(args.out)                # the arguments first, then the file system (it loads compare/)
    from ..compare import sweep, write_table
    from ..compare.files import check_folder
    from ..compare.engines import describe

    if args.param == "n_el":
        import dataclasses

        from ..compare.engines import ExudynEngine

        engines = read_engines(args.models, args.post_lock, args.allow_expensive)
        if len(engines) != 1 or not isinstance(engines[0], ExudynEngine):
            raise ParameterError("--param n_el sweeps the exudyn model: give --models exudyn[:dtau=D]")
        if engines[0].n_el is not None:
            raise ParameterError(f"--param n_el sweeps n_el, which the engine word {args.models!r} fixes too: "
                                 "leave it out of the word")
        if any(not math.isfinite(v) or v != int(v) or v < 1 for v in vals):
            raise ParameterError(f"--param n_el takes whole numbers >= 1, got {vals}")
        engines = [dataclasses.replace(engines[0], n_el=int(v)) for v in vals]
        cases = [Case(**base)]
    else:
        engines = read_engines(args.models, args.post_lock, args.allow_expensive)
        cases = [Case(**{**base, args.param: v}) for v in vals]
    check_folder("--cache", args.cache)
    result = sweep(engines, cases, cache_dir=args.cache, refresh=args.no_cache, workers=args.workers,
                   scheduler=args.scheduler, progress=not args.quiet, allow_expensive=args.allow_expensive)
    meta = {"sweep": {"param": args.param, "values": vals, "models": [e.key for e in engines],
                      "engines": [describe(e) for e in engines], **{
        k: (v if v != math.inf else "inf") for k, v in base.items()}}}
    out = Path(args.out)
    failures = out.with_name(out.stem + ".failures.csv")
    try:
        write_table(out, result.rows, meta, "boomdeploy sweep")
        write_table(failures, [{"model": r.engine.name, **r.case.as_dict(), "status": r.status.value,
                                "reason": r.reason} for r in result.failed], meta, "boomdeploy sweep failures")
    except OSError as err:
        raise OSError(err.errno, f"{err.strerror} (every point is in the cache {args.cache}: "
                                 "the same command writes the table without computing)") from None
    repeated = f", {result.repeated} repeated" if result.repeated else ""
    kinds = {s: sum(r.status.value == s for r in result.failed) for s in ("failed", "no-lockup")}
    print(f"{len(result.records)} points ({result.computed} computed, {result.cached} from the cache{repeated}), "
          f"{kinds['failed']} failed, {kinds['no-lockup']} without lock-up: {out}, {failures}")
    return 0


def do_certify(args) -> int:
    from ..compare import get_engine
    from ..compare.certify import Outcome, certify
    from ..compare.certify_report import write_report

    try:
        engine = allowing(get_engine(args.engine), args.allow_expensive)
    except ParameterError as exc:
        raise ParameterError(f"argument SPEC: {exc}") from None
    cases = None if args.cases is None else items(args.cases, "--cases")
    from ..compare.files import check_folder

    check_folder("--out", args.out)     # before the runs, not after them
    say = None if args.quiet else (lambda line: print(line, file=sys.stderr, flush=True))
    cert = certify(engine, cases=cases, workers=args.workers, convergence=args.convergence, progress=say,
                   allow_expensive=args.allow_expensive)
    report = write_report(cert, args.out, plots=not args.no_plots)
    print(cert.summary())
    print(f"report: {report} and {report.with_suffix('.html')}")
    return {Outcome.PASSED: 0, Outcome.FAILED: NOT_CERTIFIED, Outcome.PARTIAL: PARTIAL}[cert.outcome]


def do_reproduce(args) -> int:
    from ..compare import manifest
    from ..compare.files import check_folder

    check_folder("--out", args.out)
    index = manifest.fresh(args.out, "quick" if args.quick else "full")   # warm: no numba, exudyn, matplotlib
    if index is not None:
        print(f"{index} is up to date (same source, libraries and plan; {manifest.NAME})")
        return 0
    from ..compare.reproduce import FULL, QUICK, reproduce

    index = reproduce(args.out, QUICK if args.quick else FULL, workers=args.workers,
                      progress=not args.quiet)
    print(f"wrote {index}")
    return 0


COMMANDS = {"run": do_run, "compare": do_compare, "sweep": do_sweep, "certify": do_certify,
            "reproduce": do_reproduce, "simulate": do_simulate}
