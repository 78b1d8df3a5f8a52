"""The command line's words: every subcommand's options, with the types that read them."""
from __future__ import annotations

import argparse

from ..case import ParameterError

def number(text: str) -> float:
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
    from ..cost import check_workers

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
    p.add_argument("--k", type=number, required=k_required, help="stiffness parameter k = kbar L / EI (> 0)"
                   + ("; required" if k_required else "; required unless --param k (no default)"))
    p.add_argument("--m-T", dest="m_T", type=number, help="tip mass / boom mass (>= 0; default 1)")
    p.add_argument("--m-R", dest="m_R", type=number,
                   help="half hub mass / boom mass (> 0, or inf for a fixed hub; default inf)")
    p.add_argument("--zeta", type=number, help="root damping ratio, 0 <= zeta < 1 (default 0)")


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


DESCRIPTION = "Deploy flexible space booms on reduced or full models: run, compare, sweep, simulate, certify, reproduce."
ENGINE_WORDS = ("comma-separated engine words: levels, ritz[:modes=N], exudyn[:n_el=N:dtau=D], mujoco[:n=N:dt=D], installed "
                "plug-in names, package.module:callable[:opt=val...] (docs/engines.md)")
POST_LOCK = ("also solve the post-lock-up vibration for this many periods of its first mode (default: none, "
             "deployment only)")
FLAGS = {"k": "--k", "m_T": "--m-T", "m_R": "--m-R", "zeta": "--zeta"}
NAMED = {**FLAGS, "tau_max": "--tau-max", "post_lock_periods": "--post-lock", "dtau": "--dtau",
         "tol.tau_D": "--tol-tau-D", "tol.w_lock": "--tol-w-lock"}
"""The option an error names by the parameter its message begins with."""


def _add_run(sub, levels) -> None:
    run = sub.add_parser("run", help="deploy one case on one model and print the result")
    run.add_argument("--model", default="f4", help="an engine word: a reduced level (" + ", ".join(levels)
                     + "), exudyn[:n_el=N:dtau=D], mujoco[:n=N:dt=D], a plug-in name or "
                     "package.module:callable[:opt=val...] (default f4)")
    run.add_argument("--modes", type=_modes, help="ritz: number of modes N (default 2, 4, 8, 16 for k up to "
                     "0.3, 2, 10, beyond: tau_D within the full model's error bar + 1e-3; docs/ritz.md)")
    _add_case_arguments(run)
    run.add_argument("--post-lock", dest="post_lock", type=number, metavar="PERIODS", help=POST_LOCK)
    run.add_argument("--n-el", dest="n_el", type=int,
                     help="Exudyn: cable elements per boom (default: chosen and refined to --tol-*)")
    run.add_argument("--dtau", type=number, help="Exudyn: time step in tau (default: chosen and refined)")
    run.add_argument("--tol-tau-D", dest="tol_tau_D", type=number,
                     help="Exudyn: target error bar of tau_D when --n-el/--dtau are not given (default 1e-3)")
    run.add_argument("--tol-w-lock", dest="tol_w_lock", type=number,
                     help="Exudyn: target error bar of w_lock/L (default 2e-3)")
    run.add_argument("--tau-max", dest="tau_max", type=number,
                     help="no lock-up by this tau is status no-lockup (default: 3 damped rigid lock-up "
                          "times, at least 10 for Exudyn and 100 for the reduced levels)")
    _add_allow_expensive(run)
    run.add_argument("--json", action="store_true", help="print one JSON object (default: a table)")


def _add_compare(sub) -> None:
    cmp_ = sub.add_parser("compare", help="one case on several models: the error table against the first")
    cmp_.add_argument("--models", default="f4,linear", help=ENGINE_WORDS + "; the first is the reference "
                      "(default f4,linear)")
    _add_case_arguments(cmp_)
    cmp_.add_argument("--post-lock", dest="post_lock", type=number, metavar="PERIODS", help=POST_LOCK)
    cmp_.add_argument("--out", help="also write the table, with the case, engines, results and versions in its "
                      "header, to this .csv or .md file (default: none)")
    cmp_.add_argument("--json", action="store_true", help="print one JSON object instead of the table: the case, "
                      "the engines, each result and the table's rows (default: the table)")
    _add_allow_expensive(cmp_)


def _add_sweep(sub) -> None:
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
    sw.add_argument("--post-lock", dest="post_lock", type=number, metavar="PERIODS", help=POST_LOCK)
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


def _add_simulate(sub) -> None:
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


def _add_certify(sub) -> None:
    cert = sub.add_parser("certify", help="certify an engine against the reference table: DIR/report.md, "
                          "report.html, errors.csv; exit status 0 when it passes, 5 when not, 6 when --cases "
                          "passes a part of the table only")
    cert.add_argument("engine", metavar="SPEC", help="engine word: a level, exudyn[:...], mujoco[:n=N:dt=D], "
                      "a plug-in name or package.module:callable[:opt=val...]")
    cert.add_argument("--out", default="certification", help="report folder (default certification/)")
    cert.add_argument("--cases", help="comma-separated reference case names: a partial run, which says PARTIAL "
                      "and exits 6 when they pass, never a certificate (default: all)")
    cert.add_argument("--workers", type=_workers, help="local processes (default: all cores)")
    cert.add_argument("--convergence", type=int, metavar="N", help="reference cases rerun on the engine's "
                      "refined discretisation (default 3; 0: none)")
    cert.add_argument("--no-plots", action="store_true", help="no history plots (default: plots in DIR/figures/)")
    _add_quiet(cert)
    _add_allow_expensive(cert)


def _add_reproduce(sub) -> None:
    rep = sub.add_parser("reproduce", help="regenerate the memo's figures 3-9, check its claims, and more")
    rep.add_argument("--out", default="out", help="output folder (default out/); its cache/ makes reruns cheap")
    rep.add_argument("--quick", action="store_true", help="coarse grids and meshes, minutes -> seconds "
                     "(default: the full grids)")
    rep.add_argument("--workers", type=_workers, help="local processes (default: all cores)")
    _add_quiet(rep)


def build_parser() -> argparse.ArgumentParser:
    """The ``boomdeploy`` parser: one subparser per command."""
    from ..reduced.levels import REGISTRY

    levels = tuple(lv.name for lv in REGISTRY if not lv.printed)
    parser = _Parser(prog="boomdeploy", description=DESCRIPTION)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    _add_run(sub, levels)
    for add in (_add_compare, _add_sweep, _add_simulate, _add_certify, _add_reproduce):
        add(sub)
    return parser
