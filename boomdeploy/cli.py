"""The command line: ``boomdeploy run ...`` (and the commands later layers add).

Errors in the input end with a one-line message that names the parameter and exit status 2.
"""
from __future__ import annotations

import argparse
import json
import math
import sys

from .case import Case, ParameterError


def _number(text: str) -> float:
    """argparse type: any float literal, inf and nan included (Case says which are allowed)."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None


def _add_case_arguments(p: argparse.ArgumentParser, k_required: bool = True) -> None:
    p.add_argument("--k", type=_number, required=k_required, help="stiffness parameter k = kbar L / EI (> 0)")
    p.add_argument("--m-T", dest="m_T", type=_number, default=1.0, help="tip mass / boom mass (>= 0; default 1)")
    p.add_argument("--m-R", dest="m_R", type=_number, default=math.inf,
                   help="half hub mass / boom mass (> 0, or inf for a fixed hub; default inf)")
    p.add_argument("--zeta", type=_number, default=0.0, help="root damping ratio, 0 <= zeta < 1 (default 0)")


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error (no usage block): scripts read the last line."""

    def error(self, message):
        self.exit(2, f"boomdeploy: error: {message}\n")


FLAGS = {"k": "--k", "m_T": "--m-T", "m_R": "--m-R", "zeta": "--zeta"}


def _parser() -> argparse.ArgumentParser:
    from .reduced.solve import LEVELS

    parser = _Parser(prog="boomdeploy", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    run = sub.add_parser("run", help="deploy one case on one model and print the result")
    run.add_argument("--model", choices=LEVELS + ("exudyn",), default="f4",
                     help="reduced level of the memo or the Exudyn model (default f4)")
    _add_case_arguments(run)
    run.add_argument("--post-lock", dest="post_lock", type=_number, metavar="PERIODS",
                     help="also solve the post-lock-up vibration for this many periods of its first mode")
    run.add_argument("--n-el", dest="n_el", type=int,
                     help="Exudyn: cable elements per boom (default: chosen and refined to --tol-*)")
    run.add_argument("--dtau", type=_number, help="Exudyn: time step in tau (default: chosen and refined)")
    run.add_argument("--tol-tau-D", dest="tol_tau_D", type=_number, default=1e-3,
                     help="Exudyn: target error bar of tau_D when --n-el/--dtau are not given (default 1e-3)")
    run.add_argument("--tol-w-lock", dest="tol_w_lock", type=_number, default=2e-3,
                     help="Exudyn: target error bar of w_lock/L (default 2e-3)")
    run.add_argument("--tau-max", dest="tau_max", type=_number,
                     help="no lock-up by this tau is status no-lockup (default: 3 damped rigid lock-up "
                          "times, at least 10 for Exudyn and 100 for the reduced levels)")
    run.add_argument("--json", action="store_true", help="print one JSON object")

    cmp_ = sub.add_parser("compare", help="one case on several models: the error table against the first")
    cmp_.add_argument("--models", default="f4,linear", help="comma-separated: levels, exudyn[:n_el=N:dtau=D]")
    _add_case_arguments(cmp_)
    cmp_.add_argument("--post-lock", dest="post_lock", type=_number, metavar="PERIODS")
    cmp_.add_argument("--out", help="also write the table to this .csv or .md file")

    sw = sub.add_parser("sweep", help="models over a range of one parameter; writes a CSV")
    sw.add_argument("--models", default="f4", help="comma-separated: levels, exudyn[:n_el=N:dtau=D]")
    sw.add_argument("--param", choices=("k", "m_T", "m_R", "zeta", "n_el"), default="k")
    grid = sw.add_mutually_exclusive_group(required=True)
    grid.add_argument("--values", help="comma-separated values of the parameter")
    grid.add_argument("--logspace", nargs=3, metavar=("START", "STOP", "N"), help="N log-spaced values")
    grid.add_argument("--linspace", nargs=3, metavar=("START", "STOP", "N"), help="N evenly spaced values")
    _add_case_arguments(sw, k_required=False)
    sw.add_argument("--post-lock", dest="post_lock", type=_number, metavar="PERIODS")
    sw.add_argument("--out", default="sweep.csv", help="CSV of all points (default sweep.csv); failures "
                    "go to the same name with .failures.csv")
    sw.add_argument("--cache", default=".boomdeploy-cache", help="cache folder (default .boomdeploy-cache)")
    sw.add_argument("--no-cache", action="store_true", help="compute every point again")
    sw.add_argument("--workers", type=int, help="local processes (default: all cores)")
    sw.add_argument("--scheduler", help="address of a Dask distributed scheduler to run on instead")
    sw.add_argument("--no-progress", action="store_true", help="no progress bar")

    rep = sub.add_parser("reproduce", help="regenerate the memo's figures 3-9, check its claims, and more")
    rep.add_argument("--out", default="out", help="output folder (default out/); its cache/ makes reruns cheap")
    rep.add_argument("--quick", action="store_true", help="coarse grids and meshes (minutes -> seconds)")
    rep.add_argument("--workers", type=int, help="local processes (default: all cores)")
    rep.add_argument("--no-progress", action="store_true", help="no progress bars")
    return parser


def _run(args) -> int:
    case = Case(k=args.k, m_T=args.m_T, m_R=args.m_R, zeta=args.zeta)
    _check_post_lock(args.post_lock)
    from .compare.engines import ExudynEngine, ReducedEngine

    if args.model == "exudyn":
        engine = ExudynEngine(args.n_el, args.dtau, args.post_lock, tau_max=args.tau_max,
                              tol_tau_D=args.tol_tau_D, tol_w_lock=args.tol_w_lock)
    else:
        engine = ReducedEngine(args.model, args.post_lock, tau_max=args.tau_max)
    summary = engine(case).summary()
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(format_table(summary))
    return 0


def _check_post_lock(periods):
    from .result import check_periods

    if periods is not None:
        check_periods("--post-lock", periods)


def _check_out(path: str) -> None:
    """Refuse a table name before the computation, not after it."""
    if not path.endswith((".csv", ".md")):
        raise ParameterError(f"--out must end in .csv or .md, got {path!r}")


def _grid_number(text: str) -> float:
    try:
        return _number(text)
    except argparse.ArgumentTypeError as exc:
        raise ParameterError(f"--values/--logspace/--linspace: {exc}") from None


def _engines(text: str, post_lock):
    from .compare import get_engine

    return [get_engine(w, post_lock_periods=post_lock) for w in text.split(",") if w.strip()]


def _compare(args) -> int:
    from .compare import compare_case, write_table
    from .compare.files import markdown_text

    _check_post_lock(args.post_lock)
    if args.out:
        _check_out(args.out)
    case = Case(k=args.k, m_T=args.m_T, m_R=args.m_R, zeta=args.zeta)
    engines = _engines(args.models, args.post_lock)
    if len(engines) < 2:
        raise ParameterError("--models needs at least two models to compare")
    results, rows = compare_case(case, engines)
    meta = {"case": case.as_dict(), "reference": engines[0].name,
            "results": [{k: v for k, v in r.summary().items() if k not in ("case", "provenance", "info")}
                        for r in results]}
    print(markdown_text(rows, meta, f"Errors against {engines[0].name}"), end="")
    if args.out:
        write_table(args.out, rows, meta, f"Errors against {engines[0].name}")
    return 0


def _grid(args) -> list[float]:
    import numpy as np

    if args.values is not None:
        vals = [_grid_number(v) for v in args.values.split(",") if v.strip()]
    else:
        a, b, n = args.logspace or args.linspace
        a, b = _grid_number(a), _grid_number(b)
        if not n.isdigit():
            raise ParameterError(f"the number of values must be a whole number, got {n!r}")
        n = int(n)
        if n < 1:
            raise ParameterError(f"the number of values must be >= 1, got {n}")
        if args.logspace and (a <= 0 or b <= 0):
            raise ParameterError("--logspace needs START and STOP > 0")
        vals = list(np.geomspace(a, b, n) if args.logspace else np.linspace(a, b, n))
    if not vals:
        raise ParameterError(f"no values given for --param {args.param}")
    return [float(v) for v in vals]


def _sweep(args) -> int:
    from pathlib import Path

    from .compare import sweep, write_table

    _check_post_lock(args.post_lock)
    _check_out(args.out)
    vals = _grid(args)
    base = {"k": args.k, "m_T": args.m_T, "m_R": args.m_R, "zeta": args.zeta}
    if args.k is None and args.param != "k":
        raise ParameterError("argument --k: required unless --param k")
    if args.param == "n_el":
        import dataclasses

        from .compare.engines import ExudynEngine

        engines = _engines(args.models, args.post_lock)
        if len(engines) != 1 or not isinstance(engines[0], ExudynEngine):
            raise ParameterError("--param n_el sweeps the exudyn model: give --models exudyn[:dtau=D]")
        if any(v != int(v) or v < 1 for v in vals):
            raise ParameterError(f"--param n_el takes whole numbers >= 1, got {vals}")
        engines = [dataclasses.replace(engines[0], n_el=int(v)) for v in vals]
        cases = [Case(**base)]
    else:
        engines = _engines(args.models, args.post_lock)
        cases = [Case(**{**base, args.param: v}) for v in vals]
    result = sweep(engines, cases, cache_dir=None if args.no_cache else args.cache, workers=args.workers,
                   scheduler=args.scheduler, progress=not args.no_progress)
    meta = {"sweep": {"param": args.param, "values": vals, "models": [e.key for e in engines], **{
        k: (v if v != math.inf else "inf") for k, v in base.items() if k != args.param}}}
    out = Path(args.out)
    write_table(out, result.rows, meta, "boomdeploy sweep")
    failures = out.with_name(out.stem + ".failures.csv")
    write_table(failures, [{k: r.get(k) for k in ("model", "k", "m_T", "m_R", "zeta", "status", "reason")}
                           for r in result.failures], meta, "boomdeploy sweep failures")
    print(f"{len(result.rows)} points ({result.computed} computed, {len(result.rows) - result.computed} "
          f"from the cache), {len(result.failures)} without lock-up: {out}, {failures}")
    return 0


def _reproduce(args) -> int:
    from .compare.reproduce import FULL, QUICK, reproduce

    if args.workers is not None and args.workers < 1:
        raise ParameterError(f"--workers must be >= 1, got {args.workers}")
    index = reproduce(args.out, QUICK if args.quick else FULL, workers=args.workers,
                      progress=not args.no_progress)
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
    rows.append(("boomdeploy", summary["provenance"]["boomdeploy"]))
    width = max(len(str(k)) for k, _ in rows)
    return "\n".join(f"{str(k):<{width}}  {v}" for k, v in rows)


def main(argv=None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    try:
        return {"run": _run, "compare": _compare, "sweep": _sweep, "reproduce": _reproduce}[args.command](args)
    except ParameterError as exc:
        name = str(exc).split()[0]
        where = f"argument {FLAGS[name]}: " if name in FLAGS else ""
        print(f"boomdeploy: error: {where}{exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("boomdeploy: interrupted (finished points are in the cache)", file=sys.stderr)
        return 130
    except Exception as exc:  # the CLI's promise: a message, never a traceback
        print(f"boomdeploy: error: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1
