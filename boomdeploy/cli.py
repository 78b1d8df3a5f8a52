"""Deploy flexible space booms on reduced or full models: run, compare, sweep, simulate, certify, reproduce.

Exit status: 0 done (``run``: locked; ``certify``: passed), 2 bad input (a one-line message naming
the parameter), 3 ``run`` ended without lock-up, 4 ``run`` failed, 5 ``certify``: the engine did not
pass, 1 any other error (one line, no traceback), 130 interrupted (Ctrl-C), 141 stdout closed early
(e.g. piped into ``head``).
"""
from __future__ import annotations

import argparse
import errno
import json
import math
import os
import signal
import sys
import threading
import warnings

from .case import Case, ParameterError, check_tau_max, positive
from .cost import check_count


def _number(text: str) -> float:
    """argparse type: any float literal, inf and nan included (Case says which are allowed); one
    that underflows to 0 (1e-400) is refused as such, not read as 0."""
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if x == 0 and any(c in "123456789" for c in text.lower().split("e")[0]):
        raise argparse.ArgumentTypeError(f"{text!r} underflows to 0 in double precision")
    return x


def _workers(text: str) -> int:
    """argparse type of --workers: a whole number from 1 to what the machine's memory holds."""
    from .cost import check_workers

    try:
        return check_workers("--workers", int(text))
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc).removeprefix("--workers ") if isinstance(exc, ParameterError)
                                         else f"must be a whole number >= 1, got {text!r}") from None


def _modes(text: str) -> int:
    """argparse type of --modes: a whole number >= 1."""
    if not text.strip().isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"must be a whole number >= 1, got {text!r}")
    return int(text)


def _add_case_arguments(p: argparse.ArgumentParser, k_required: bool = True) -> None:
    # defaults are Case's (None here: a sweep can tell a given value from a default)
    p.add_argument("--k", type=_number, required=k_required, help="stiffness parameter k = kbar L / EI (> 0)"
                   + ("; required" if k_required else "; required unless --param k (no default)"))
    p.add_argument("--m-T", dest="m_T", type=_number, help="tip mass / boom mass (>= 0; default 1)")
    p.add_argument("--m-R", dest="m_R", type=_number,
                   help="half hub mass / boom mass (> 0, or inf for a fixed hub; default inf)")
    p.add_argument("--zeta", type=_number, help="root damping ratio, 0 <= zeta < 1 (default 0)")


def _given(args) -> dict:
    """The case parameters given on the command line (the others take Case's defaults)."""
    return {name: getattr(args, name) for name in FLAGS if getattr(args, name) is not None}


def _add_allow_expensive(p: argparse.ArgumentParser) -> None:
    p.add_argument("--allow-expensive", dest="allow_expensive", action="store_true",
                   help="run even where the estimated CPU time passes the cost guard's budgets (a point: "
                        "250 s; a command's points together: 30 min; docs/schema.md) (default: such a run "
                        "is refused, with its estimate)")


def _add_quiet(p: argparse.ArgumentParser) -> None:
    # --no-progress: the earlier spelling, kept so that scripts written for it still run
    p.add_argument("-q", "--quiet", "--no-progress", dest="quiet", action="store_true",
                   help="no progress display (default: on stderr, the stage, runs done of all, time left)")


class _Once(argparse._StoreAction):
    """An option's value, given once: a second ``--k 2`` after ``--k 1`` is a slip, not a choice."""

    def __call__(self, parser, namespace, values, option_string=None):
        given = namespace.__dict__.setdefault("_given_once", set())
        if self.dest in given:
            parser.error(f"argument {option_string}: given more than once")
        given.add(self.dest)
        super().__call__(parser, namespace, values, option_string)


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error (no usage block): scripts read the last line; every option
    that takes a value takes it once."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.register("action", None, _Once)
        self.register("action", "store", _Once)

    def error(self, message):
        self.exit(2, f"boomdeploy: error: {message}\n")


ENGINE_WORDS = ("comma-separated engine words: levels, ritz[:modes=N], exudyn[:n_el=N:dtau=D], mujoco[:n=N:dt=D], installed "
                "plug-in names, package.module:callable[:opt=val...] (docs/engines.md)")
POST_LOCK = ("also solve the post-lock-up vibration for this many periods of its first mode (default: none, "
             "deployment only)")
FLAGS = {"k": "--k", "m_T": "--m-T", "m_R": "--m-R", "zeta": "--zeta"}
NAMED = {**FLAGS, "tau_max": "--tau-max", "post_lock_periods": "--post-lock", "dtau": "--dtau",
         "tol.tau_D": "--tol-tau-D", "tol.w_lock": "--tol-w-lock"}
"""The option an error names by the parameter its message begins with."""


def _parser() -> argparse.ArgumentParser:
    from .reduced.levels import REGISTRY

    levels = tuple(lv.name for lv in REGISTRY if not lv.printed)
    parser = _Parser(prog="boomdeploy", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    run = sub.add_parser("run", help="deploy one case on one model and print the result")
    run.add_argument("--model", default="f4", help="an engine word: a reduced level (" + ", ".join(levels)
                     + "), exudyn[:n_el=N:dtau=D], mujoco[:n=N:dt=D], a plug-in name or "
                     "package.module:callable[:opt=val...] (default f4)")
    run.add_argument("--modes", type=_modes, help="ritz: number of modes N (default 2, 4, 8, 16 for k up to "
                     "0.3, 2, 10, beyond: tau_D within the full model's error bar + 1e-3; docs/ritz.md)")
    _add_case_arguments(run)
    run.add_argument("--post-lock", dest="post_lock", type=_number, metavar="PERIODS", help=POST_LOCK)
    run.add_argument("--n-el", dest="n_el", type=int,
                     help="Exudyn: cable elements per boom (default: chosen and refined to --tol-*)")
    run.add_argument("--dtau", type=_number, help="Exudyn: time step in tau (default: chosen and refined)")
    run.add_argument("--tol-tau-D", dest="tol_tau_D", type=_number,
                     help="Exudyn: target error bar of tau_D when --n-el/--dtau are not given (default 1e-3)")
    run.add_argument("--tol-w-lock", dest="tol_w_lock", type=_number,
                     help="Exudyn: target error bar of w_lock/L (default 2e-3)")
    run.add_argument("--tau-max", dest="tau_max", type=_number,
                     help="no lock-up by this tau is status no-lockup (default: 3 damped rigid lock-up "
                          "times, at least 10 for Exudyn and 100 for the reduced levels)")
    _add_allow_expensive(run)
    run.add_argument("--json", action="store_true", help="print one JSON object (default: a table)")

    cmp_ = sub.add_parser("compare", help="one case on several models: the error table against the first")
    cmp_.add_argument("--models", default="f4,linear", help=ENGINE_WORDS + "; the first is the reference "
                      "(default f4,linear)")
    _add_case_arguments(cmp_)
    cmp_.add_argument("--post-lock", dest="post_lock", type=_number, metavar="PERIODS", help=POST_LOCK)
    cmp_.add_argument("--out", help="also write the table, with the case, engines, results and versions in its "
                      "header, to this .csv or .md file (default: none)")
    cmp_.add_argument("--json", action="store_true", help="print one JSON object instead of the table: the case, "
                      "the engines, each result and the table's rows (default: the table)")
    _add_allow_expensive(cmp_)

    sw = sub.add_parser("sweep", help="models over a range of one parameter; writes a CSV")
    sw.add_argument("--models", default="f4", help=ENGINE_WORDS + " (default f4)")
    sw.add_argument("--param", choices=("k", "m_T", "m_R", "zeta", "n_el"), default="k",
                    help="the parameter swept: a case parameter, or n_el, the elements per boom of --models exudyn "
                         "(default k)")
    grid = sw.add_mutually_exclusive_group(required=True)
    grid.add_argument("--values", help="comma-separated values of the parameter")
    grid.add_argument("--logspace", nargs=3, metavar=("START", "STOP", "N"), help="N log-spaced values")
    grid.add_argument("--linspace", nargs=3, metavar=("START", "STOP", "N"), help="N evenly spaced values")
    _add_case_arguments(sw, k_required=False)
    sw.add_argument("--post-lock", dest="post_lock", type=_number, metavar="PERIODS", help=POST_LOCK)
    sw.add_argument("--out", default="sweep.csv", help="CSV of all points (default sweep.csv); failures "
                    "go to the same name with .failures.csv")
    sw.add_argument("--cache", default=".boomdeploy-cache", help="cache folder (default .boomdeploy-cache)")
    sw.add_argument("--no-cache", action="store_true",
                    help="compute every point again, the results still going to the cache (default: points "
                         "in the cache are read, not computed)")
    sw.add_argument("--workers", type=_workers, help="local processes (default: all cores)")
    sw.add_argument("--scheduler", metavar="ADDR", help="run on this Dask distributed scheduler, "
                    "[tcp://]host:port, instead of local processes (default: none)")
    _add_quiet(sw)
    _add_allow_expensive(sw)

    sim = sub.add_parser("simulate", help="run a scenario file (TOML: hub, booms, end) on the Exudyn model")
    sim.add_argument("file", help="scenario file (.toml), e.g. examples/tri_boom.toml")
    sim.add_argument("--json", action="store_true", help="print one JSON object (default: a summary table)")
    sim.add_argument("--out", help="also write the histories (CSV) and the summary (JSON) into this folder "
                     "(default: none)")
    sim.add_argument("--nondimensional", action="store_true", help="outputs over the scenario's [scales] "
                     "(default: in the scenario's units)")
    sim.add_argument("--shapes-at", dest="shapes_at", metavar="T1,T2,...",
                     help="boom shapes at these instants (in the scenario's time unit), written to "
                          "--out as NAME_shapes.csv (default: none)")
    _add_allow_expensive(sim)
    sim.add_argument("--every", type=float, metavar="DT",
                     help="with --out: one CSV row per DT of time (in the units of the t column) and at "
                          "each lock-up, instead of every solver step; the summary still reads every step "
                          "(default: every step)")

    cert = sub.add_parser("certify", help="certify an engine against the reference table: DIR/report.md, "
                          "report.html, errors.csv; exit status 0 when it passes, 5 when not")
    cert.add_argument("engine", metavar="SPEC", help="engine word: a level, exudyn[:...], mujoco[:n=N:dt=D], "
                      "a plug-in name or package.module:callable[:opt=val...]")
    cert.add_argument("--out", default="certification", help="report folder (default certification/)")
    cert.add_argument("--cases", help="comma-separated reference case names (default: all)")
    cert.add_argument("--workers", type=_workers, help="local processes (default: all cores)")
    cert.add_argument("--convergence", type=int, metavar="N", help="reference cases rerun on the engine's "
                      "refined discretisation (default 3; 0: none)")
    cert.add_argument("--no-plots", action="store_true", help="no history plots (default: plots in DIR/figures/)")
    _add_quiet(cert)
    _add_allow_expensive(cert)

    rep = sub.add_parser("reproduce", help="regenerate the memo's figures 3-9, check its claims, and more")
    rep.add_argument("--out", default="out", help="output folder (default out/); its cache/ makes reruns cheap")
    rep.add_argument("--quick", action="store_true", help="coarse grids and meshes, minutes -> seconds "
                     "(default: the full grids)")
    rep.add_argument("--workers", type=_workers, help="local processes (default: all cores)")
    _add_quiet(rep)
    return parser


EXIT = {"locked": 0, "no-lockup": 3, "failed": 4}
"""``run``'s exit status by the result's status (README, "Exit status")."""
NOT_CERTIFIED = 5
"""``certify``'s exit status when the engine does not pass (README, "Exit status")."""


def _run(args) -> int:
    case = Case(**_given(args))
    _check_post_lock(args.post_lock)
    if args.tau_max is not None:
        check_tau_max("tau_max", args.tau_max)
    from .words import check_word

    try:
        check_word(args.model)              # an unknown word before the engines (and numpy) load
    except ParameterError as exc:
        raise ParameterError(f"argument --model: {exc}") from None
    from .compare.engines import ExudynEngine, check_points, get_engine, safe_run
    from .compare.plugins import as_engine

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
        engine = _allowing(engine, args.allow_expensive)
    check_points([(engine, case)], allow_expensive=args.allow_expensive, command="run")
    from .compare.engines import ReducedEngine

    # a reduced level's compiled solve cannot hear Ctrl-C in this thread; Exudyn must stay in it (its
    # interrupt flag is the main thread's, and a C++ solve abandoned at exit aborts the process)
    work = lambda: safe_run(engine, case)          # noqa: E731
    result = _in_a_thread(work) if isinstance(engine, ReducedEngine) else work()
    summary = {**result.summary(), "engine": _describe(engine)}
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


def _simulate(args) -> int:
    from .scenario import read

    sc = read(args.file)
    if args.every is not None:
        positive("--every", args.every)
        if not args.out:
            raise ParameterError("--every thins the histories written to --out: give --out DIR too")
    if args.out:
        from .compare.files import check_folder

        check_folder("--out", args.out)
    from .compare.files import scenario_record, write_scenario
    from .models.outputs import simulate_scenario   # Exudyn only once the command runs
    from .scenario import ScenarioError

    shapes_at = () if args.shapes_at is None else tuple(_grid_number("--shapes-at", x)
                                                        for x in _items(args.shapes_at, "--shapes-at"))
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
        print(f"{sc.name or args.file}: {summary['status']} ({summary['reason']})")
        for x in summary["lockups"]:
            print(f"  boom {x['boom']} locked at t = {x['t']:.10g}, theta' = {x['theta_dot']:.6g}, w = {x['w']:.6g}")
        for w in summary["warnings"]:
            print(f"  warning ({w['kind']}): {w['message']}")
        print(f"  {'output':<18}{'min':>14}{'t_min':>11}{'max':>14}{'t_max':>11}{'final':>14}")
        for name, o in summary["outputs"].items():
            if o is not None:
                print(f"  {name:<18}{o['min']:>14.6g}{o['t_min']:>11.5g}{o['max']:>14.6g}{o['t_max']:>11.5g}"
                      f"{o['final']:>14.6g}")
    return EXIT[summary["status"]]


def _describe(engine) -> dict:
    from .compare.plugins import describe

    return describe(engine)


def _check_post_lock(periods):
    if periods is not None:
        from .result import check_periods

        check_periods("--post-lock", periods)


def _check_out(path: str) -> None:
    """Refuse a table name, or a place it cannot be written, before the computation, not after it."""
    from .compare.files import check_file

    if not path.endswith((".csv", ".md")):
        raise ParameterError(f"--out must end in .csv or .md, got {path!r}")
    check_file("--out", path)


def _grid_number(flag: str, text: str) -> float:
    try:
        x = _number(text)
    except argparse.ArgumentTypeError as exc:
        raise ParameterError(f"{flag}: {exc}") from None
    if math.isnan(x):
        raise ParameterError(f"{flag}: not a number: {text!r}")
    return x


def _repeated(items) -> list:
    """The items given more than once, sorted (counted once each: a grid may hold 1e6 values)."""
    from collections import Counter

    return sorted(x for x, n in Counter(items).items() if n > 1)


def _items(text: str, flag: str) -> list[str]:
    """The items of a comma-separated list (--models, --cases, --values, --shapes-at): an empty or
    a repeated item is refused by ``flag`` (a slip, which the list would silently drop or run twice)."""
    items = [w.strip() for w in text.split(",")]
    if "" in items:
        raise ParameterError(f"{flag}: an empty item in {text!r}")
    repeated = _repeated(items)
    if repeated:
        raise ParameterError(f"{flag}: {', '.join(map(repr, repeated))} given more than once in {text!r}")
    return items


def _engines(text: str, post_lock, allow_expensive: bool = False):
    from .compare import get_engine

    words = _items(text, "--models")
    engines = [get_engine(w, post_lock_periods=post_lock) for w in words]
    seen = {}
    for w, e in zip(words, engines):        # ritz:modes=2 and ritz:modes=02: one engine twice
        if e.key in seen:
            raise ParameterError(f"--models: {seen[e.key]!r} and {w!r} are the same engine")
        seen[e.key] = w
    return [_allowing(e, allow_expensive) for e in engines]


def _allowing(engine, allow_expensive: bool):
    """``engine``, told of --allow-expensive where it keeps a guard of its own (the full model's,
    inside deploy), whichever word made it (exudyn:n_el=10000 as well as exudyn)."""
    from .compare.engines import ExudynEngine

    if allow_expensive and isinstance(engine, ExudynEngine):
        import dataclasses

        return dataclasses.replace(engine, allow_expensive=True)
    return engine


def _compare(args) -> int:
    _check_post_lock(args.post_lock)
    case = Case(**_given(args))         # the arguments first, then the file system (it loads compare/)
    if args.out:
        _check_out(args.out)
    from .compare import compare_case, write_table
    from .compare.files import markdown_table, table_record

    engines = _engines(args.models, args.post_lock, args.allow_expensive)
    if len(engines) < 2:
        raise ParameterError("--models needs at least two models to compare")
    from .compare.engines import check_points

    check_points([(e, case) for e in engines], allow_expensive=args.allow_expensive, command="compare")
    results, rows = compare_case(case, engines)
    names = [e.name for e in engines]
    if len(set(names)) < len(names):   # one engine with other options: the rows name the words typed
        import dataclasses

        words = _items(args.models, "--models")
        rows = [dataclasses.replace(r, model=words[i + 1], against=words[0]) for i, r in enumerate(rows)]
        results = [dataclasses.replace(r, model=w) for r, w in zip(results, words)]
    meta = {"case": case.as_dict(), "reference": engines[0].name, "engines": [_describe(e) for e in engines],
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


def _grid(args) -> list[float]:
    if args.values is not None:
        flag = "--values"
        vals = [_grid_number("--values", v) for v in _items(args.values, "--values")]
    else:
        flag = "--logspace" if args.logspace else "--linspace"
        import numpy as np

        a, b, n = args.logspace or args.linspace
        a, b = _grid_number(flag, a), _grid_number(flag, b)
        if not (math.isfinite(a) and math.isfinite(b)):
            raise ParameterError(f"{flag} needs finite START and STOP, got {a} and {b}")
        if not n.isdigit():
            raise ParameterError(f"the number of values must be a whole number, got {n!r}")
        n = int(n)
        if n < 1:
            raise ParameterError(f"the number of values must be >= 1, got {n}")
        check_count(flag, n, args.allow_expensive)     # before a grid of 1e8 values is made
        if args.logspace and (a <= 0 or b <= 0):
            raise ParameterError("--logspace needs START and STOP > 0")
        vals = [float(v) for v in (np.geomspace(a, b, n) if args.logspace else np.linspace(a, b, n))]
    repeated = _repeated(vals)
    if repeated:                  # 1 and 1.0, or --linspace 1 1 3: the same point more than once
        raise ParameterError(f"{flag}: {', '.join(f'{v:g}' for v in repeated)} given more than once")
    return vals


def _sweep(args) -> int:
    from pathlib import Path

    _check_post_lock(args.post_lock)
    vals = _grid(args)
    base = _given(args)
    if args.param in base:
        raise ParameterError(f"{FLAGS[args.param]} is swept by --param {args.param}: give its values in "
                             "--values/--logspace/--linspace only")
    if args.k is None and args.param != "k":
        raise ParameterError("argument --k: required unless --param k")
    if args.scheduler is not None and args.workers is not None:
        raise ParameterError("--workers: a Dask --scheduler runs on its own workers; give one of the two")
    if args.scheduler is not None:
        from .compare.sweep import check_scheduler

        check_scheduler("--scheduler", args.scheduler)
    _check_out(args.out)                # the arguments first, then the file system (it loads compare/)
    from .compare import sweep, write_table
    from .compare.files import check_folder

    if args.param == "n_el":
        import dataclasses

        from .compare.engines import ExudynEngine

        engines = _engines(args.models, args.post_lock, args.allow_expensive)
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
        engines = _engines(args.models, args.post_lock, args.allow_expensive)
        cases = [Case(**{**base, args.param: v}) for v in vals]
    check_folder("--cache", args.cache)
    result = sweep(engines, cases, cache_dir=args.cache, refresh=args.no_cache, workers=args.workers,
                   scheduler=args.scheduler, progress=not args.quiet, allow_expensive=args.allow_expensive)
    meta = {"sweep": {"param": args.param, "values": vals, "models": [e.key for e in engines],
                      "engines": [_describe(e) for e in engines], **{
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


def _certify(args) -> int:
    from .compare import get_engine
    from .compare.certify import certify
    from .compare.certify_report import write_report

    try:
        engine = _allowing(get_engine(args.engine), args.allow_expensive)
    except ParameterError as exc:
        raise ParameterError(f"argument SPEC: {exc}") from None
    cases = None if args.cases is None else _items(args.cases, "--cases")
    from .compare.files import check_folder

    check_folder("--out", args.out)     # before the runs, not after them
    say = None if args.quiet else (lambda line: print(line, file=sys.stderr, flush=True))
    cert = certify(engine, cases=cases, workers=args.workers, convergence=args.convergence, progress=say,
                   allow_expensive=args.allow_expensive)
    report = write_report(cert, args.out, plots=not args.no_plots)
    print(cert.summary())
    print(f"report: {report} and {report.with_suffix('.html')}")
    return 0 if cert.passed else NOT_CERTIFIED


def _reproduce(args) -> int:
    from .compare import manifest
    from .compare.files import check_folder

    check_folder("--out", args.out)
    index = manifest.fresh(args.out, "quick" if args.quick else "full")   # warm: no numba, exudyn, matplotlib
    if index is not None:
        print(f"{index} is up to date (same source, libraries and plan; {manifest.NAME})")
        return 0
    from .compare.reproduce import FULL, QUICK, reproduce

    index = reproduce(args.out, QUICK if args.quick else FULL, workers=args.workers,
                      progress=not args.quiet)
    print(f"wrote {index}")
    return 0


def format_table(summary: dict) -> str:
    """A readable two-column table of a result summary."""
    rows = [("model", summary["model"]), ("status", summary["status"]), ("reason", summary["reason"])]
    rows += [(k, v) for k, v in summary["case"].items()]
    errors = summary.get("errors") or {}
    for key in ("tau_D", "w_lock", "theta_dot_lock", "v_lock", "M_R_peak"):
        if key in summary:
            v, e = summary[key], errors.get(key)
            rows.append((key, "-" if v is None else f"{v:.10g}" + ("" if e is None else f" +- {e:.2g}")))
    rows += [("warning", w["message"]) for w in summary.get("warnings", [])]
    if "engine" in summary:
        rows.append(("engine version", summary["engine"]["version"]))
    rows.append(("boomdeploy", summary["provenance"]["boomdeploy"]))
    width = max(len(str(k)) for k, _ in rows)
    return "\n".join(f"{str(k):<{width}}  {v}" for k, v in rows)


def _one_line_warning(message, category, filename, lineno, file=None, line=None):
    print(f"boomdeploy: warning: {message}", file=sys.stderr)


def main(argv=None) -> int:
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as done:        # --help, or a bad argument (already said, in one line): its status
        return done.code
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _one_line_warning
            return {"run": _run, "compare": _compare, "sweep": _sweep, "certify": _certify,
                    "reproduce": _reproduce, "simulate": _simulate}[args.command](args)
    except ParameterError as exc:
        name = str(exc).split()[0]
        where = f"argument {NAMED[name]}: " if name in NAMED else ""
        print(f"boomdeploy: error: {where}{exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        signal.signal(signal.SIGINT, signal.SIG_DFL)    # a second Ctrl-C ends the process at once
        cache = args.cache if args.command == "sweep" else \
            os.path.join(args.out, "cache") if args.command == "reproduce" else None
        kept = f": finished points are in the cache {cache}" if cache else \
            ": no report was written" if args.command == "certify" else ""
        print(f"boomdeploy: interrupted{kept}", file=sys.stderr)
        return 130
    except BrokenPipeError:   # the reader left (| head): no more output, no traceback at exit's flush
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 128 + signal.SIGPIPE
    except Exception as exc:  # the CLI's promise: a message, never a traceback
        what = f"{type(exc).__name__}: " if not isinstance(exc, OSError) else \
            "writing the output: " if exc.errno == errno.ENOSPC and not exc.filename else ""   # stdout, a full disk
        print(f"boomdeploy: error: {what}{exc}", file=sys.stderr)
        return 1
