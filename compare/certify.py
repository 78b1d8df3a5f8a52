"""Certification: an engine against the reference table (compare/reference.py), one verdict.

``certify(engine)`` runs the engine on every reference case (with the case's post-lock window),
checks each result against the result schema (compare/schema.py, inside ``safe_run``), compares
its scalars with the reference and its error bars, and, where the engine has a discretisation of
its own (``engine.refined()``), reruns a few cases on the finer one.  ``write_report`` writes
DIR/report.md, DIR/report.html, DIR/errors.csv and the history plots.

The rule, per case and quantity q in (tau_D, w_lock, theta_dot_lock, v_lock, M_R_peak):

    |q_engine - q_ref| <= bar_ref(q) + abs(q) + rel(q) |q_ref|            (TOLERANCES)

bar_ref: the reference's own error bar (0 where it has none); abs, rel: what this project allows an
engine beyond it (1e-3 in tau_D, 2e-3 in w_lock and v_lock over L, 2 % of theta_dot_lock (+2e-2),
1 % of M_R_peak (+2e-3)).  A quantity the reference does not give (nan) is not judged, nor one it
cannot give converged (compare.reference.not_converged, with the reason in the report):
theta_dot_lock without damping, where the root rate is a modal series with no limit, and M_R_peak
without damping, the post-lock peak that inherits it (docs/reference.md has the measurements).  A
case passes when the engine's status is the reference's and every judged quantity is inside.

Fragile cases (the reference's theta came within FRAGILE_MARGIN of pi/2 before it crossed,
Concern.FRAGILE_PASSAGE: a small change of the model can move the first passage to the near miss)
are marked and judged with FRAGILE_FACTOR times the allowance.  A fragile case also passes by
crossing at one of the reference's near misses (ReferenceCase.near_misses): a model that differs
from the reference by more than the margin in theta may cross there instead, as the reference's own
mesh ladder does (docs/reference.md).  That is judged strictly, with the plain allowance: tau_D
against the near miss's tau, w_lock and v_lock against the reference's histories there;
theta_dot_lock and M_R_peak are not judged (at a near miss the reference's post-lock answer belongs
to its own later passage).  The report says which way each fragile case passed.  The engine passes
when every case passes.
"""
from __future__ import annotations

import dataclasses
import math
import os
import time
from dataclasses import dataclass
from enum import Enum

from ..case import Case, ParameterError
from ..result import QUANTITIES, Deployment, Status
from ..cost import check_workers
from .engines import check_points, safe_run
from .match import PairErrors, pair_errors, to_frame
from .engines import describe


@dataclass(frozen=True)
class Tolerance:
    """What an engine may differ from the reference beyond its error bar: abs + rel |reference|."""

    abs: float
    rel: float = 0.0

    def allowed(self, reference: float, bar: float, factor: float = 1.0) -> float:
        return factor * ((bar if math.isfinite(bar) else 0.0) + self.abs + self.rel * abs(reference))


TOLERANCES = {"tau_D": Tolerance(1e-3), "w_lock": Tolerance(2e-3), "theta_dot_lock": Tolerance(2e-2, 2e-2),
              "v_lock": Tolerance(2e-3), "M_R_peak": Tolerance(2e-3, 1e-2)}
FRAGILE_FACTOR = 10.0
CONVERGENCE_CASES = 3     # reference cases rerun on the engine's refined discretisation


@dataclass(frozen=True)
class Check:
    """One quantity of one case: engine value, reference value, its bar, the allowance, verdict
    (None: not judged, the reference or the engine gives no value)."""

    quantity: str
    engine: float
    reference: float
    bar: float
    allowed: float
    passed: bool | None
    note: str = ""                   # why it is not judged

    @property
    def error(self) -> float:
        return self.engine - self.reference


@dataclass(frozen=True)
class CaseReport:
    name: str
    case: Case
    fragile: bool
    reference_status: Status
    status: Status
    reason: str
    checks: tuple[Check, ...]
    histories: PairErrors | None
    seconds: float
    problems: tuple[str, ...]
    passage: str = ""                # fragile cases: how the first passage was judged
    post_lock_periods: float | None = None   # the post-lock window the case ran with (the reference's)

    @property
    def passed(self) -> bool:
        return not self.problems

    def as_dict(self) -> dict:
        row = {"case": self.name, **self.case.as_dict(), "fragile": self.fragile, "verdict":
               "pass" if self.passed else "FAIL", "status": self.status.value,
               "reference_status": self.reference_status.value, "post_lock_periods": self.post_lock_periods}
        by = {c.quantity: c for c in self.checks}
        for q in QUANTITIES:     # every column in every row, empty where not judged: one table shape
            c = by.get(q)
            row[f"{q}"] = None if c is None else c.engine
            row[f"{q}_ref"] = None if c is None else c.reference
            row[f"{q}_bar"] = None if c is None else c.bar
            row[f"d_{q}"] = None if c is None else c.error
            row[f"{q}_allowed"] = None if c is None else c.allowed
        row["not_judged"] = "; ".join(f"{c.quantity}: {c.note}" for c in self.checks if c.passed is None)
        row["passage"] = self.passage
        if self.histories is not None:
            row["theta_max_abs"] = self.histories.theta_max_abs
            row["w_max_abs"] = self.histories.w_max_abs
        row["seconds"] = self.seconds
        row["problems"] = "; ".join(self.problems)
        return row


@dataclass(frozen=True)
class Convergence:
    """One case on the engine and on its refined discretisation: the change of each scalar."""

    name: str
    refined: str                     # the refined engine's key
    changes: dict                    # quantity -> |q - q_refined| (nan where absent)
    seconds: float
    status: Status

    def as_dict(self) -> dict:
        return {"case": self.name, **{f"|d {q}|": v for q, v in self.changes.items()},
                "refined_status": self.status.value, "refined_seconds": self.seconds, "refined": self.refined}


class Outcome(str, Enum):
    """A certificate's verdict: PASSED only on every case of the reference table; a subset of it
    (``cases=``, ``--cases``) that passes is PARTIAL, never a certificate."""

    PASSED = "PASSED"
    FAILED = "FAILED"
    PARTIAL = "PARTIAL"


@dataclass(frozen=True)
class Certificate:
    engine: dict                     # name, version, key
    cases: tuple[CaseReport, ...]
    convergence: tuple[Convergence, ...]
    seconds: float
    reference: str                   # where the reference table came from
    results: tuple[Deployment, ...] = dataclasses.field(default=(), compare=False, repr=False)
    references: tuple = dataclasses.field(default=(), compare=False, repr=False)
    convergence_error: str = ""      # why the convergence study could not run (refined() raised)
    table_size: int | None = None    # the reference table's cases (None: the cases run are all of it)

    @property
    def complete(self) -> bool:
        """Whether every case of the reference table was run."""
        return self.table_size is None or len(self.cases) == self.table_size

    @property
    def outcome(self) -> Outcome:
        if not self.cases or self.failures:
            return Outcome.FAILED
        return Outcome.PASSED if self.complete else Outcome.PARTIAL

    @property
    def passed(self) -> bool:
        """Certified: every case of the whole reference table passes."""
        return self.outcome is Outcome.PASSED

    def tally(self) -> str:
        """"n/m reference cases pass", with "of the table's N" for a partial run."""
        of = "" if self.complete else f" (a partial run: {len(self.cases)} of the table's {self.table_size})"
        return f"{len(self.cases) - len(self.failures)}/{len(self.cases)} reference cases pass{of}"

    @property
    def failures(self) -> tuple[CaseReport, ...]:
        return tuple(c for c in self.cases if not c.passed)

    def to_frame(self):
        """The error table as a pandas DataFrame, one row per reference case."""
        return to_frame(self.cases, index="case")

    def summary(self) -> str:
        e = self.engine
        head = f"engine {e['name']!r} (version {e['version']}): {self.outcome.value} certification, {self.tally()}"
        return "\n".join([head] + [f"- {c.name}: {'; '.join(c.problems)}" for c in self.failures])


def with_post_lock(engine, periods: float | None):
    """The engine asked for ``periods`` post-lock-up periods (None: none)."""
    if getattr(engine, "post_lock_periods", None) == periods:
        return engine
    if dataclasses.is_dataclass(engine) and "post_lock_periods" in {f.name for f in dataclasses.fields(engine)}:
        try:
            return dataclasses.replace(engine, post_lock_periods=periods)
        except ParameterError:   # a function without a post_lock_periods parameter
            pass
    return engine              # it cannot be asked: M_R_peak is judged as missing where needed


def _timed(engine, case: Case) -> tuple[Deployment, float]:
    start = time.perf_counter()
    result = safe_run(engine, case)
    return result, time.perf_counter() - start


def run_all(tasks: list[tuple[object, Case]], workers: int = 1) -> list[tuple[Deployment, float]]:
    """Each (engine, case) through safe_run, timed, on ``workers`` processes."""
    if workers <= 1 or len(tasks) <= 1:
        return [_timed(e, c) for e, c in tasks]
    from .sweep import owned_pool

    with owned_pool(workers) as pool:   # Ctrl-C ends the running cases too, not after them
        return list(pool.map(_timed, *zip(*tasks)))


def reference_result(ref) -> Deployment:
    """A reference case as a Deployment (for the matched-history errors)."""
    return Deployment(ref.case, "reference", ref.status, "reference table", tau_D=ref.tau_D, w_lock=ref.w_lock,
                      theta_dot_lock=ref.theta_dot_lock, v_lock=ref.v_lock, histories=ref.histories)


def takes_post_lock(engine, periods: float | None) -> bool:
    """Whether ``engine`` runs the post-lock window of ``periods`` when asked (``with_post_lock``)."""
    return getattr(with_post_lock(engine, periods), "post_lock_periods", None) == periods


def _checks(ref, result: Deployment, factor: float, at=None, asked: bool = True) -> tuple[list[Check], list[str]]:
    """The quantities of a locked result against the reference's answer, or (``at``: a NearMiss)
    against the reference's histories at its near miss."""
    skip = {n.quantity: n.reason for n in ref.not_converged}
    if at is not None:
        refs = {"tau_D": at.tau, "w_lock": at.w, "v_lock": at.v}
        skip.update({q: f"not judged at a near miss (tau = {at.tau:.4g})" for q in ("theta_dot_lock", "M_R_peak")})
    checks: list[Check] = []
    problems: list[str] = []
    for q in QUANTITIES:
        r = refs[q] if at is not None and q in refs else getattr(ref, q)
        bar, x = getattr(ref.errors, q), result.value(q)
        if not math.isfinite(r):
            continue
        allowed = TOLERANCES[q].allowed(r, bar, factor)
        if q in skip:
            checks.append(Check(q, x, r, bar, allowed, None, f"not judged: {skip[q]}"))
            continue
        ok = math.isfinite(x) and abs(x - r) <= allowed
        checks.append(Check(q, x, r, bar, allowed, ok))
        if not math.isfinite(x):
            hint = "" if q != "M_R_peak" else " (it was asked for the reference's post-lock window)" if asked \
                else " (it takes no post_lock_periods, so it could not be asked for the post-lock window)"
            problems.append(f"{q}: the engine gives none{hint}")
        elif not ok:
            problems.append(f"{q} = {x + 0.0:.6g} differs from the reference {r:.6g} by {x - r:+.3g}, "
                            f"more than the {allowed:.3g} allowed")
    return checks, problems


def judge(ref, result: Deployment, seconds: float, asked: bool = True) -> CaseReport:
    """One reference case against the engine's result (the rule of this module's docstring)."""
    fragile = bool(ref.fragile)
    problems: list[str] = []
    checks: list[Check] = []
    passage = ""
    if result.status is Status.FAILED:
        problems.append(f"failed: {result.reason}")
    elif result.status is not ref.status:
        problems.append(f"status {result.status.value}, the reference is {ref.status.value}")
    if result.status is ref.status is Status.LOCKED:
        checks, found = _checks(ref, result, FRAGILE_FACTOR if fragile else 1.0, asked=asked)
        passage = "at the reference's crossing" if fragile else ""
        if found and fragile:
            for miss in ref.near_misses:
                alt, alt_found = _checks(ref, result, 1.0, at=miss)
                if not alt_found:
                    checks, found = alt, []
                    passage = (f"at the reference's near miss at tau = {miss.tau:.4g} (theta {miss.margin:.2g} rad "
                               f"below pi/2), not at its crossing at {ref.tau_D:.4g}")
                    break
            else:
                passage = "neither at the reference's crossing nor at a near miss of it"
        problems += found
    hist = None
    if result.histories is not None and ref.histories is not None:
        hist = pair_errors(result, reference_result(ref))
    return CaseReport(ref.name, ref.case, fragile, ref.status, result.status, result.reason, tuple(checks), hist,
                      seconds, tuple(problems), passage, ref.post_lock_periods)


def load_reference():
    """The project's reference table (compare/reference.py)."""
    from .reference import load

    try:
        return tuple(load())
    except FileNotFoundError:
        raise ParameterError("the reference table (boomdeploy/compare/reference.json) is not installed: "
                             "python -m boomdeploy.compare.reference makes it") from None


def certify(engine, *, reference=None, cases: list[str] | None = None, workers: int | None = None,
            convergence: int | None = None, progress=None, allow_expensive: bool = False) -> Certificate:
    """Certify ``engine`` on the reference cases (all, or those named in ``cases``).

    reference: a sequence of reference cases (default: the project's table); workers: processes
    (default: all cores); convergence: how many cases to rerun on ``engine.refined()`` (default
    CONVERGENCE_CASES; 0: none; engines without ``refined`` have none); progress: a callable
    given one line per stage; allow_expensive: run beyond the cost guard (boomdeploy.cost), which
    judges the cases' runs before the first one."""
    start = time.perf_counter()
    refs = tuple(reference) if reference is not None else load_reference()
    table_size = len(refs)
    where = "given by the caller" if reference is not None else "boomdeploy.compare.reference"
    if cases is not None:
        repeated = sorted({c for c in cases if list(cases).count(c) > 1})
        if repeated:
            raise ParameterError(f"reference case(s) {repeated} given more than once")
        known = {r.name: r for r in refs}
        unknown = [c for c in cases if c not in known]
        if unknown:
            raise ParameterError(f"unknown reference case(s) {unknown}; known: {', '.join(known)}")
        refs = tuple(known[c] for c in cases)
    if not refs:
        raise ParameterError("no reference cases to certify on")
    workers = (os.cpu_count() or 1) if workers is None else check_workers("workers", workers)
    if convergence is not None and (isinstance(convergence, bool) or not isinstance(convergence, int) or convergence < 0):
        raise ParameterError(f"convergence (reference cases rerun refined) must be a whole number >= 0, got {convergence!r}")
    tasks = [(with_post_lock(engine, r.post_lock_periods), r.case) for r in refs]
    check_points(tasks, allow_expensive=allow_expensive, command=f"certify {engine.name}")
    say = progress or (lambda line: None)
    say(f"certifying {engine.name} on {len(refs)} reference case{'s' if len(refs) > 1 else ''} "
        f"({workers} worker{'s' if workers > 1 else ''})")
    runs = run_all(tasks, workers)
    reports = tuple(judge(r, res, s, asked=r.post_lock_periods is None or takes_post_lock(engine, r.post_lock_periods))
                    for r, (res, s) in zip(refs, runs))
    conv: tuple[Convergence, ...] = ()
    conv_error = ""
    n_conv = CONVERGENCE_CASES if convergence is None else convergence
    if n_conv > 0 and hasattr(engine, "refined"):
        # the cheapest non-fragile locked cases: the refined run costs ~8x (MuJoCo: 2N hinges, dt / 4)
        picks = sorted((i for i, r in enumerate(refs) if not r.fragile and r.status is Status.LOCKED
                        and runs[i][0].locked), key=lambda i: runs[i][1])[:n_conv]
        try:
            finer = engine.refined()
        except Exception as exc:     # the engine's own method: its failure is the report's, not ours
            conv_error = f"the engine's refined() raised {type(exc).__name__}: {exc}"
        else:
            say(f"convergence: {len(picks)} cases on {finer.key}")
            fine = run_all([(with_post_lock(finer, refs[i].post_lock_periods), refs[i].case) for i in picks], workers)
            conv = tuple(Convergence(refs[i].name, finer.key, {q: abs(runs[i][0].value(q) - f.value(q))
                                                              for q in QUANTITIES}, s, f.status)
                         for i, (f, s) in zip(picks, fine))
    return Certificate(describe(engine), reports, conv, time.perf_counter() - start, where,
                       results=tuple(r for r, _ in runs), references=refs, convergence_error=conv_error,
                       table_size=table_size)


__all__ = ["certify", "Certificate", "Outcome", "CaseReport", "Check", "Convergence", "Tolerance", "TOLERANCES",
           "FRAGILE_FACTOR", "judge", "load_reference"]
