"""The reference table: converged full-model answers with error bars, for benchmarking engines.

``load()`` reads the table shipped with the package (compare/reference.json); the command that
made it is

    python -m boomdeploy.compare.reference [--workers N]      # about 10 min on 2 cores

which runs ``ReferenceEngine`` on ``CASES`` through compare.sweep (a process pool, each case
cached under .boomdeploy-cache/ as it finishes) and writes the file with its provenance.

Method.  Each case runs the Exudyn model (boomdeploy.models) at three discretisations, each
halving the mesh and the step of the one before: L1 = models.accuracy.start(case) (the default
answer's discretisation), L2, L3.  The reference is L3; the error bar of each scalar is
``ladder_bar(L1, L2, L3)``: 3 |L3 - L2| (the pair rule of models/accuracy.py, one level finer
than the default answer) where the three converge, monotonically or oscillating, at an observed
order p = log2(|L2 - L1| / |L3 - L2|) of at least 1/2, else 3 (max - min) of the three (the ladder
diverges or barely converges: it is not in the asymptotic range, so its last difference bounds
nothing).  p is recorded beside the
answer.  Undamped cases whose first passage is fragile carry that warning, and their bars say how
far the passage moves.
"""
from __future__ import annotations

import argparse
import json
import math
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np

from ..case import Case, ParameterError
from ..provenance import stamp
from ..result import FRAGILE_MARGIN, QUANTITIES, SAFETY, Caveat, Concern, Deployment, Errors, Histories, Status

INF = math.inf
POST_LOCK_PERIODS = 1.5
POST_LOCK_K_MAX = 1.0
"""Post-lock-up moments are in the table for k <= 1, the memo's fig 9 range (below the threshold,
where the root moment is the design load); above it a locked period is tens of tau long and the
finest run would cost minutes per case."""
HISTORY_POINTS = 201

# (name, k, m_T, m_R, zeta): damped and undamped, fixed and free hub, m_T 0.5-2, k 0.05-30
_TABLE = [
    *[(f"fixed-mT1-k{k:g}-z0.02", k, 1.0, INF, 0.02) for k in (0.05, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0)],
    *[(f"fixed-mT1-k{k:g}-z0", k, 1.0, INF, 0.0) for k in (0.05, 0.1, 0.3, 1.0, 3.0, 10.0)],
    *[(f"fixed-mT{m:g}-k{k:g}-z0.02", k, m, INF, 0.02) for m in (0.5, 2.0) for k in (0.1, 1.0, 10.0)],
    *[(f"free-mR1-mT1-k{k:g}-z0.02", k, 1.0, 1.0, 0.02) for k in (0.05, 0.3, 1.0, 3.0)],
    *[(f"free-mR1-mT1-k{k:g}-z0", k, 1.0, 1.0, 0.0) for k in (0.1, 1.0)],
    *[(f"free-mR0.5-mT2-k{k:g}-z0.02", k, 2.0, 0.5, 0.02) for k in (0.2, 2.0)],
    ("free-mR2-mT0.5-k0.5-z0", 0.5, 0.5, 2.0, 0.0),
]
CASES = tuple((name, Case(k=k, m_T=m_T, m_R=m_R, zeta=zeta)) for name, k, m_T, m_R, zeta in _TABLE)


@dataclass(frozen=True)
class ReferenceEngine:
    """The reference answer of one case (module docstring): an engine, so that compare.sweep
    runs the table on a pool with its cache.  info holds the ladder and the histories."""

    post_lock_periods: float = POST_LOCK_PERIODS

    @property
    def name(self) -> str:
        return "reference"

    @property
    def key(self) -> str:
        from .engines import build_version, engine_key

        return engine_key(self.name, {"post_lock_periods": self.post_lock_periods, "history_points": HISTORY_POINTS},
                    build_version("exudyn", stamp()["exudyn"]))

    def __call__(self, case: Case) -> Deployment:
        from dataclasses import replace

        from ..models import deploy
        from ..models.accuracy import start

        periods = self.post_lock_periods if case.k <= POST_LOCK_K_MAX else None
        L1 = start(case)
        ladder = [L1, L1.finer(), L1.finer().finer()]
        runs = [deploy(case, n_el=d.n_el, dtau=d.dtau, estimate=False, post_lock_periods=periods)
                for d in ladder]
        rungs = [{"n_el": d.n_el, "dtau": d.dtau, "status": r.status.value, "failure":
                  None if r.failure is None else r.failure.value,
                  **{q: _value(r, q) for q in QUANTITIES}} for d, r in zip(ladder, runs)]
        ref = runs[-1]
        info = {"ladder": rungs, "post_lock_periods": periods}
        if ref.histories is not None:
            h = ref.histories
            tau = np.linspace(h.tau[0], h.tau[-1], HISTORY_POINTS)
            info["histories"] = {"tau": tau.tolist(),
                                 **{f: np.interp(tau, h.tau, getattr(h, f)).tolist() for f in ("theta", "v", "w")}}
        if not all(r.locked for r in runs[1:]):
            return replace(ref, info=info)
        e = ladder_errors(rungs, ladder)
        orders = {q: observed_order(*(rung[q] for rung in rungs)) for q in QUANTITIES}
        info["observed_order"] = orders
        return replace(ref, errors=e, info=info)


def _value(r: Deployment, q: str) -> float | None:
    x = r.value(q)
    return float(x) if math.isfinite(x) else None


def observed_order(a, b, c) -> float | None:
    """log2(|b - a| / |c - b|): the observed order of three runs each halving h (None if undefined)."""
    if None in (a, b, c) or b == a or c == b:
        return None
    return math.log2(abs(b - a) / abs(c - b))


MIN_ORDER = 0.5
"""The lowest observed order at which the last difference of a ladder is taken to bound its error
(times SAFETY: at order p the finest run's error is |L3 - L2| / (2^p - 1), <= 2.41 |L3 - L2| for
p >= 1/2; an oscillating ladder that converges brackets its limit between its last two
runs): below it, or where the ladder diverges, the error is SAFETY times the ladder's whole
range, the rule Eca & Hoekstra (2014, J. Comput. Phys. 262, 104-130) give for data outside the
asymptotic range.  Measured: the undamped fixed-mT1-k1-z0
ladder (1.69839, 1.69777, 1.69624 in tau_D, changes growing) had a bar 3 |L3 - L2| = 4.6e-3 that
did not cover an independent converged model (the MuJoCo chain's 1.7037-1.7057 at N = 30-60)."""


def ladder_bar(a: float, b: float, c: float) -> float:
    """The error bar of the finest of three runs a, b, c, each halving mesh and step (module
    docstring): SAFETY |c - b| where they converge at order >= MIN_ORDER, else SAFETY (max - min);
    nan where one is missing."""
    if not all(x is not None and math.isfinite(x) for x in (a, b, c)):
        return math.nan
    if b != a and abs(c - b) <= 2.0 ** -MIN_ORDER * abs(b - a):
        return SAFETY * abs(c - b)
    return SAFETY * (max(a, b, c) - min(a, b, c))


def ladder_errors(rungs: list[dict], ladder) -> Errors:
    """The bars of every scalar of a three-run ladder (``rungs``: the runs' scalars, coarse to fine;
    ``ladder``: their discretisations), by ``ladder_bar``."""
    return Errors(**{q: ladder_bar(*(r[q] for r in rungs)) for q in QUANTITIES},
                  method=f"{SAFETY:g} |({ladder[2]}) - ({ladder[1]})| where ({ladder[0]}), ({ladder[1]}) and "
                         f"({ladder[2]}) converge at order >= {MIN_ORDER:g}, else {SAFETY:g} x "
                         "the range of the three: answer at the last")


UNDAMPED_ROOT_RATE = (
    "not a converged quantity of the reference without damping: a suddenly released root spring gives "
    "every flexural mode of the undamped beam an O(1) share of the root rate (mode n ~ phi_n'(0)^2 / omega_n, "
    "phi_n'(0)^2 ~ omega_n), so the modal series has no limit (docs/models.md); the reference's bars failed "
    "to cover its error in 9 of 38 cases of bench/convergence_models.py, and in 8 of the table's 9 undamped "
    "cases the two finest runs of its ladder differ by 19-52 % of it")

UNDAMPED_POST_LOCK_PEAK = (
    "not a converged quantity of the reference without damping: the rigid latch stops the root rate, and "
    "without damping every mode keeps the share of it it had at lock-up (UNDAMPED_ROOT_RATE), so the peak "
    "root moment after it grows and scatters as a model resolves more modes: at fixed-mT1-k1-z0 the "
    "reference's ladder gives 5.41, 5.42, 5.34 (n_el = 32, 64, 128), the same runs without numerical "
    "damping (spectral radius 1) 5.14, 5.67, 5.47, the ritz level 5.42, 5.69, 5.66 at N = 8, 16, 32 and "
    "the MuJoCo chain 5.27, 5.43, 5.75, 5.53 at N = 20, 30, 40, 60; in 4 of the table's 7 undamped "
    "post-lock ladders the middle run is outside the other two (docs/reference.md)")


@dataclass(frozen=True)
class NotConverged:
    """A quantity the reference cannot give as a converged answer, and why (no engine is judged on it)."""

    quantity: str
    reason: str


def not_converged(case: Case) -> tuple[NotConverged, ...]:
    """The reference quantities of ``case`` that are not converged answers: theta_dot_lock and
    M_R_peak at zeta = 0."""
    if case.zeta != 0:
        return ()
    return (NotConverged("theta_dot_lock", UNDAMPED_ROOT_RATE), NotConverged("M_R_peak", UNDAMPED_POST_LOCK_PEAK))


@dataclass(frozen=True)
class NearMiss:
    """A local maximum of the reference's theta within FRAGILE_MARGIN below pi/2 before it crossed:
    its time, gap pi/2 - theta, and the reference's w/L and v/L there."""

    tau: float
    margin: float
    w: float
    v: float


@dataclass(frozen=True)
class ReferenceCase:
    """One row of the reference table: the case, the converged answer and its error bars."""

    name: str
    case: Case
    post_lock_periods: float | None
    status: Status
    tau_D: float
    w_lock: float
    theta_dot_lock: float
    v_lock: float
    M_R_peak: float
    errors: Errors
    warnings: tuple[Caveat, ...] = ()
    histories: Histories | None = None
    observed_order: dict = field(default_factory=dict)
    ladder: tuple = ()

    @property
    def fragile(self) -> bool:
        """A fragile first passage: tau_D may jump under small changes (its bar says how far)."""
        return any(w.kind is Concern.FRAGILE_PASSAGE for w in self.warnings)

    def value(self, q: str) -> float:
        return getattr(self, q)

    @property
    def not_converged(self) -> tuple[NotConverged, ...]:
        return not_converged(self.case)

    @property
    def near_misses(self) -> tuple[NearMiss, ...]:
        """The near misses of a fragile first passage: the one its warning recorded (from the full
        history) and every other one in the stored history (the sampled maximum refined by a parabola
        through it and its neighbours), in time order; () when the passage is not fragile."""
        if not self.fragile or self.histories is None:
            return ()
        h = self.histories
        th = np.asarray(h.theta)
        found = [(w.tau, w.margin) for w in self.warnings
                 if w.kind is Concern.FRAGILE_PASSAGE and math.isfinite(w.tau)]
        for i in np.flatnonzero((th[1:-1] >= th[:-2]) & (th[1:-1] > th[2:])) + 1:
            a, b, c = th[i - 1:i + 2]
            x = 0.5 * (a - c) / (a - 2 * b + c)           # the parabola's vertex, in sample spacings
            tau = float(np.interp(i + x, np.arange(len(h.tau)), h.tau))
            gap = float(np.pi / 2 - (b - 0.25 * (a - c) * x))
            if 0 < gap < FRAGILE_MARGIN and all(abs(tau - t) > h.tau[1] - h.tau[0] for t, _ in found):
                found.append((tau, gap))
        return tuple(NearMiss(t, m, float(np.interp(t, h.tau, h.w)), float(np.interp(t, h.tau, h.v)))
                     for t, m in sorted(found))


def _num(x) -> float:
    return math.nan if x is None else float(x)


def _from_row(name: str, row: dict) -> ReferenceCase:
    h = row["info"].get("histories")
    hist = None if h is None else Histories(*(np.asarray(h[f]) for f in ("tau", "theta", "v", "w")))
    e = row.get("errors") or {}
    return ReferenceCase(
        name=name, case=Case.from_dict(row), post_lock_periods=row["info"]["post_lock_periods"],
        status=Status(row["status"]), **{q: _num(row.get(q)) for q in QUANTITIES},
        errors=Errors(**{q: _num(e.get(q)) for q in QUANTITIES}, method=e.get("method", "")),
        warnings=tuple(Caveat(Concern(w["kind"]), w["message"], _num(w["tau"]), _num(w["margin"]))
                       for w in row.get("warnings", [])),
        histories=hist, observed_order=row["info"].get("observed_order", {}),
        ladder=tuple(row["info"]["ladder"]))


DATA = "reference.json"


def load(path: str | Path | None = None) -> tuple[ReferenceCase, ...]:
    """The reference table (the shipped one, or the file at ``path``)."""
    text = Path(path).read_text() if path is not None else \
        resources.files("boomdeploy.compare").joinpath(DATA).read_text()
    doc = json.loads(text)
    return tuple(_from_row(c["name"], c["result"]) for c in doc["cases"])


def build(out: str | Path, *, workers: int | None = None, cache_dir: str | Path | None = ".boomdeploy-cache",
          progress: bool = True, only: tuple[str, ...] = ()) -> Path:
    """Compute the table (CASES x ReferenceEngine) and write it to ``out`` with its provenance.
    ``only``: recompute just these cases and keep the other rows of the existing ``out``; every
    row keeps its own engine key (package version and source hash) and provenance."""
    from .files import atomic_write
    from .sweep import sweep

    unknown = set(only) - {name for name, _ in CASES}
    if unknown:
        raise ParameterError(f"--only: unknown reference case(s) {sorted(unknown)}")
    out = Path(out)
    old = {c["name"]: c for c in json.loads(out.read_text())["cases"]} if only else {}
    todo = [(name, c) for name, c in CASES if not only or name in only]
    engine = ReferenceEngine()
    # the table's converged runs are costly by design (docs/reference.md): no cost guard
    res = sweep([engine], [c for _, c in todo], cache_dir=cache_dir, workers=workers, progress=progress,
                allow_expensive=True)
    new = {name: {"name": name, "result": row} for (name, _), row in zip(todo, res.rows)}
    doc = {"what": "boomdeploy reference table: converged Exudyn answers with error bars",
           "method": __doc__.split("Method.")[1].strip(),
           "command": "python -m boomdeploy.compare.reference" + (f" --only {','.join(only)}" if only else ""),
           "provenance": stamp(), "cases": [new.get(name) or old[name] for name, _ in CASES]}
    atomic_write(out, json.dumps(doc, indent=1, sort_keys=True) + "\n")
    return out


def markdown(table: tuple[ReferenceCase, ...]) -> str:
    """The table as the page docs/reference.md shows it: value +- bar, observed orders, warnings."""
    def cell(r, q):
        v, e = r.value(q), getattr(r.errors, q)
        return "-" if not math.isfinite(v) else f"{v:.6g} +- {e:.1g}" if math.isfinite(e) else f"{v:.6g}"

    def order(r, q):
        p = r.observed_order.get(q)
        return "-" if p is None else f"{p:.1f}"

    lines = ["| case | k | m_T | m_R | zeta | tau_D | w_lock | theta_dot_lock | v_lock | M_R_peak | p(tau_D) | "
             "p(w_lock) | warnings |", "|" + "---|" * 13]
    for r in table:
        c = r.case
        lines.append(f"| {r.name} | {c.k:g} | {c.m_T:g} | {c.m_R:g} | {c.zeta:g} | "
                     + " | ".join(cell(r, q) for q in QUANTITIES)
                     + f" | {order(r, 'tau_D')} | {order(r, 'w_lock')} | "
                     + ("; ".join(sorted({w.kind.value for w in r.warnings})) or "-") + " |")
    return "\n".join(lines) + "\n"


TABLE_BEGIN, TABLE_END = "<!-- reference table: begin -->", "<!-- reference table: end -->"


def with_table(page: str, table: str) -> str:
    """``page`` with the text between its TABLE_BEGIN and TABLE_END lines replaced by ``table``
    (the page's prose is kept); a page without them gets both, around the table, at its end."""
    block = f"{TABLE_BEGIN}\n{table}{TABLE_END}\n"
    if TABLE_BEGIN in page and TABLE_END in page:
        head, rest = page.split(TABLE_BEGIN, 1)
        return head + block + rest.split(TABLE_END, 1)[1].lstrip("\n")
    return page + ("\n" if page and not page.endswith("\n") else "") + block


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m boomdeploy.compare.reference", description=__doc__.splitlines()[0])
    p.add_argument("--out", default=str(Path(__file__).with_name(DATA)), help="file to write (default: the shipped one)")
    p.add_argument("--workers", type=int, help="local processes (default: all cores)")
    p.add_argument("--cache", default=".boomdeploy-cache", help="cache folder")
    p.add_argument("--markdown", help="also write the table as Markdown into this page, between its "
                   "reference-table markers (docs/reference.md)")
    p.add_argument("--only", default="", help="comma-separated case names: recompute only these rows")
    a = p.parse_args(argv)
    out = build(a.out, workers=a.workers, cache_dir=a.cache, only=tuple(filter(None, a.only.split(","))))
    print(f"wrote {out}")
    if a.markdown:
        page = Path(a.markdown)
        page.write_text(with_table(page.read_text() if page.exists() else "", markdown(load(out))))
        print(f"wrote the table into {a.markdown}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
