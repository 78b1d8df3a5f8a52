"""Answers of the full model with error bars: a pair of discretisations, refined to a target.

``deploy(case)`` is the public entry point of the Exudyn model.  Every answer comes from two runs:
the reported one at (n_el, dtau) and a companion at (n_el / 2, 2 dtau).  Mesh and step are
halved together, so the difference D_q = |q(n_el, dtau) - q(n_el/2, 2 dtau)| of each scalar q sees
both sources of error.  If the error of a run behaves as C h^p, the reported run's error is
D_q / (2^p - 1).  The error bar is Roache's grid convergence index for two grids,
GCI = F_s D_q / (2^p - 1) with the safety factor F_s = 3 and p = 1, i.e. 3 D_q: p = 1 is the
lowest order observed (w_lock converges at p ~ 0.9-1.5 in dtau, because deployment starts with
the flexible modes' accelerations at zero; tau_D at p ~ 2-3; docs/models.md), and the factor
covers orders somewhat below it and a pair not yet in the asymptotic range.  The answer is not
extrapolated: the observed orders differ between quantities and cases, and an extrapolated
answer would lose that bound.

Without a fixed discretisation the pair starts from ``start(case)`` and is refined, each level
halving both, until the bars of tau_D and w_lock are within the target (``Accuracy``) or a
limit (finest mesh, wall time, the solver's resolution) stops it; a warning then says so.  An
undamped first passage (zeta = 0) may never settle: the bars show it, and a fragile passage
carries its own warning (``boomdeploy.result.fragile_passage``).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

from ..case import Case, ParameterError, positive, rigid_tau_D
from ..cost import POINT_OVERHEAD, Cost
from ..result import QUANTITIES, SAFETY, Caveat, Concern, Deployment, Errors, check_window

from . import build as B
from .budget import SECONDS_PER_ELEMENT_STEP, WALL_LIMIT, check_budget, estimated_cost
from .memo import check_run, simulate
from .solver import residual_floor

TAU_LIMIT_FLOOR = 10.0
"""tau: the full model's no-lock-up limit is at least this (Case.tau_limit); it locks by
tau ~ 2 below the threshold and earlier above it (docs/reproduce.md)."""

RESOLUTION = 1e4
"""The driving torque k pi/2 must be this many times the round-off floor of the elastic forces
(solver.residual_floor): Newton's absolute tolerance sits 10x above that floor, so the root's
acceleration is resolved to ~1e-3 relative.  Measured: below a ratio of ~2e2 tau_D departs from
the rigid limit by ~1e-3 (k = 1e-8, n_el = 32)."""


K_MAX = 1000.0
"""The stiffest spring, k = kbar L / EI, the full model answers: at the default refinement k = 100
converges (docs/models.md: n_el = 32 within 5e-4), k = 1000 locks with error bars of ~1 % of tau_D,
while k = 3000 and 1e5 "locked" with bars of 72 % and 170 % and k = 1e12 ended past pi/2 (a broken
result).  The release's root moment k pi/2 bends the root more sharply as k grows, in a layer no
mesh of at most tol.max_n_el = 128 elements resolves beyond this."""


DTAU_MAX_FRACTION = 1 / 32
"""The longest step as a fraction of the rigid lock-up time: at n_el = 4, dtau = 0.1 (1/16) lost the
lock-up crossing, 0.3 broke the solver and 1 ended past pi/2; the default is 5e-4 (1/3000)."""


@dataclass(frozen=True)
class Accuracy:
    """Target of the error bars of tau_D and w_lock (absolute: tau, and over L) and the limits of
    the refinement: finest mesh ``max_n_el`` and ``wall`` seconds for all runs of one answer."""

    tau_D: float = 1e-3
    w_lock: float = 2e-3
    max_n_el: int = 128
    wall: float = 300.0

    def __post_init__(self):
        for name in ("tau_D", "w_lock", "wall"):
            positive(f"tol.{name}", getattr(self, name))
        for name in ("tau_D", "w_lock"):    # a bar as large as the quantity itself is no target
            if getattr(self, name) > 1:
                raise ParameterError(f"tol.{name} must be at most 1 (tau_D ~ 1.6, |w_lock| <= 1), got "
                                     f"{getattr(self, name):g}")
        if isinstance(self.max_n_el, bool) or not isinstance(self.max_n_el, int) or self.max_n_el < 2:
            raise ParameterError(f"tol.max_n_el must be an integer >= 2, got {self.max_n_el!r}")

    def met(self, e: Errors) -> bool:
        return e.tau_D <= self.tau_D and e.w_lock <= self.w_lock


@dataclass(frozen=True)
class Discretisation:
    n_el: int
    dtau: float

    def coarser(self) -> "Discretisation":
        return Discretisation(max(1, self.n_el // 2), 2.0 * self.dtau)

    def finer(self) -> "Discretisation":
        return Discretisation(2 * self.n_el, 0.5 * self.dtau)

    def __str__(self) -> str:
        return f"n_el = {self.n_el}, dtau = {self.dtau:g}"


def start(case: Case) -> Discretisation:
    """The first reported discretisation of the refinement.  Measured (docs/models.md): below
    k = 10, (32, 5e-4) is within 5e-4 of (128, 1.25e-4) in tau_D and w_lock for damped cases;
    at k = 100, n_el = 16 is 0.07 off in tau_D, n_el = 32 within 5e-4."""
    return Discretisation(32, 5e-4) if case.k <= 10 else Discretisation(64, 2.5e-4)




def errors(fine: Deployment, coarse: Deployment, d: Discretisation) -> Errors:
    """The error bars SAFETY |fine - coarse| of every scalar both runs have (nan where one lacks it)."""
    def diff(a, b):
        return SAFETY * abs(a - b) if math.isfinite(a) and math.isfinite(b) else math.nan

    values = {q: diff(fine.value(q), coarse.value(q)) for q in QUANTITIES}
    return Errors(**values,
                  method=f"{SAFETY:g} |({d}) - ({d.coarser()})|: answer at the first, companion at the second")


def resolved(case: Case, s: B.Spec) -> bool:
    """Whether the driving torque stands RESOLUTION times above the elastic forces' round-off."""
    return case.k * math.pi / 2 >= RESOLUTION * residual_floor(B.scenario_of(s))


def deploy(case: Case, *, n_el: int | None = None, dtau: float | None = None, tol: Accuracy = Accuracy(),
           estimate: bool = True, tau_max: float | None = None, post_lock_periods: float | None = None,
           full: bool = False, axial_factor: float | None = None, spectral_radius: float = 0.8,
           wall_limit: float = WALL_LIMIT, allow_expensive: bool = False, **builder_options) -> Deployment:
    """Exudyn deployment of ``case`` on the memo's tau, with error bars (module docstring).

    n_el, dtau: the reported discretisation (cable elements per boom, fixed step in tau); both
    None: chosen by ``start`` and refined until ``tol`` is met; one given: the other is its
    ``start(case)``'s and there is no refinement.  estimate: False runs the one
    discretisation and gives no error bars (cheaper; for convergence studies).  tau_max: no
    lock-up by then is NO_LOCKUP (None: ``case.tau_limit(TAU_LIMIT_FLOOR)``, which grows with
    heavy damping).  post_lock_periods: window after lock-up in first-mode periods of the locked
    boom (None: no post-lock-up run).  full: both booms on one free hub (else the half model).
    axial_factor: EA L^2/EI (None: ``build.axial_factor_for(k)``).  spectral_radius:
    generalized-alpha rho_inf.  wall_limit: wall-clock guard in s of each run.  allow_expensive:
    run even where the estimated cost is far beyond the usual (``check_cost``).  builder_options:
    other ``build.Spec`` fields (spring_law, latch, hub_radius).
    """
    adaptive = n_el is None and dtau is None
    chosen = plan(case, n_el=n_el, dtau=dtau, tol=tol, estimate=estimate, tau_max=tau_max,
                  post_lock_periods=post_lock_periods, full=full, axial_factor=axial_factor,
                  spectral_radius=spectral_radius, wall_limit=wall_limit, allow_expensive=allow_expensive,
                  **builder_options)
    first, tau_max, base = chosen.first, chosen.tau_max, chosen.spec
    started = time.perf_counter()

    def run(d: Discretisation) -> Deployment:
        model = B.build_model(replace(base, n_el=d.n_el))
        return simulate(model, case, dtau=d.dtau, tau_max=tau_max, post_lock_periods=post_lock_periods,
                          spectral_radius=spectral_radius, wall_limit=wall_limit)

    fine = run(first)
    if not estimate:
        return fine
    d, coarse = first, run(first.coarser())
    while True:
        if not (fine.locked and coarse.locked):
            caveat = Caveat(Concern.ERROR_BAR, f"no error estimate: the companion run ({d.coarser()}) "
                            f"gave status {coarse.status.value}, the answer's run ({d}) {fine.status.value}")
            return _answer(fine, None, d, (caveat,), started)
        e = errors(fine, coarse, d)
        if not adaptive or tol.met(e):
            break
        nxt = d.finer()
        # the next run costs about 4x the last one (twice the elements, twice the steps)
        predicted = time.perf_counter() - started + 4.0 * fine.info["wall_time_s"]
        stop = ("the finest mesh allowed (tol.max_n_el = %d)" % tol.max_n_el if nxt.n_el > tol.max_n_el else
                "the wall-time budget (tol.wall = %g s)" % tol.wall if predicted > tol.wall else
                "the solver's resolution of k" if not resolved(case, replace(base, n_el=nxt.n_el)) else None)
        if stop:
            break
        d, coarse, fine = nxt, fine, run(nxt)
    caveats = ()
    if not tol.met(e):
        caveats = (Caveat(Concern.ERROR_BAR,
                          f"error bars above the target: tau_D +- {e.tau_D:.2g} (target {tol.tau_D:g}), w_lock +- "
                          f"{e.w_lock:.2g} (target {tol.w_lock:g}) at {d}"
                          + (f"; refinement stopped by {stop}" if adaptive else "")),)
    return _answer(fine, e, d, caveats, started)


def plan(case: Case, *, n_el: int | None = None, dtau: float | None = None, tol: Accuracy = Accuracy(),
         estimate: bool = True, tau_max: float | None = None, post_lock_periods: float | None = None,
         full: bool = False, axial_factor: float | None = None, spectral_radius: float = 0.8,
         wall_limit: float = WALL_LIMIT, allow_expensive: bool = False,
         **builder_options) -> "Plan":
    """What ``deploy`` (same options) checks and chooses before any run: the answer's first
    discretisation, tau_max and the base Spec; ParameterError where deploy would refuse.  Cheap:
    sweeps call it for every point before the first one (ExudynEngine.check)."""
    if not isinstance(case, Case):
        raise ParameterError(f"case must be a boomdeploy.Case, got {case!r}")
    if not isinstance(tol, Accuracy):
        raise ParameterError(f"tol must be a boomdeploy.models.Accuracy, got {tol!r}")
    if not isinstance(estimate, bool):
        raise ParameterError(f"estimate must be True or False, got {estimate!r}")
    if not isinstance(full, bool):
        raise ParameterError(f"full must be True or False, got {full!r}")
    if post_lock_periods is not None:
        check_window(case, post_lock_periods)
    first = start(case)
    if n_el is not None or dtau is not None:
        first = Discretisation(first.n_el if n_el is None else n_el, first.dtau if dtau is None else dtau)
    adaptive = n_el is None and dtau is None
    tau_max = case.tau_limit(TAU_LIMIT_FLOOR) if tau_max is None else tau_max
    check_run(dtau=first.dtau, tau_max=tau_max, post_lock_periods=post_lock_periods,
                spectral_radius=spectral_radius, wall_limit=wall_limit)
    if first.dtau > DTAU_MAX_FRACTION * rigid_tau_D(case.zeta):
        raise ParameterError(f"dtau = {first.dtau:g} takes fewer than {1 / DTAU_MAX_FRACTION:g} steps to the rigid "
                             f"lock-up time {rigid_tau_D(case.zeta):.3g}: the lock-up crossing cannot be located "
                             f"(dtau <= {DTAU_MAX_FRACTION * rigid_tau_D(case.zeta):.3g})")
    try:
        base = B.spec(case, n_el=first.n_el, full=full, axial_factor=axial_factor, **builder_options)
        fine_enough = resolved(case, base)           # builds the case's scenario: its ranges are checked
    except ParameterError as err:     # the scenario's own ranges, in the names of the case
        raise ParameterError(f"the full model cannot represent k = {case.k:g}, m_T = {case.m_T:g}, "
                             f"m_R = {case.m_R:g}: {err}") from None
    if not fine_enough:
        raise ParameterError(
            f"at n_el = {first.n_el}, k = {case.k:g} is below what the full model resolves: the driving "
            f"torque k pi/2 is within {RESOLUTION:g}x of the round-off of the elastic forces (which grows with "
            "n_el); the boom is rigid there to |w/L| ~ k: fewer elements, or the rigid level (--model rigid)")
    if case.k > K_MAX:
        raise ParameterError(
            f"k = {case.k:g} is above what the full model answers (k <= {K_MAX:g}): the release's root moment "
            "k pi/2 bends the root in a layer its meshes do not resolve (at k = 3000 the error bars were 72 % of "
            "tau_D); a reduced level (ritz) reaches further")
    element_steps = check_cost(case, first, tau_max=tau_max, post_lock_periods=post_lock_periods, full=full,
                               estimate=estimate, allow_expensive=allow_expensive)
    # the refinement's runs, up to the finest mesh, as deploy makes them (it stops at tol.wall)
    ladder, d = 0.0, first.finer()
    while adaptive and estimate and d.n_el <= tol.max_n_el:
        ladder += estimated_cost(case, n_el=d.n_el, dtau=d.dtau, tau_max=tau_max,
                                   post_lock_periods=post_lock_periods, full=full)[0]
        d = d.finer()
    return Plan(first, tau_max, base, element_steps, ladder, tol.wall)


@dataclass(frozen=True)
class Plan:
    """What ``plan`` chose: the answer's first discretisation, the no-lock-up limit, the base Spec,
    and the element-steps its runs are estimated to take (``check_cost``)."""

    first: Discretisation
    tau_max: float
    spec: B.Spec
    element_steps: float
    refinement_element_steps: float = 0.0
    wall: float = math.inf

    @property
    def cost(self) -> Cost:
        """The CPU cost of the planned runs at most (boomdeploy.cost): the answer's run and its
        companion, and the refinement to the finest mesh, which deploy stops at ``wall`` seconds."""
        seconds = SECONDS_PER_ELEMENT_STEP * self.element_steps
        refinement = min(SECONDS_PER_ELEMENT_STEP * self.refinement_element_steps, self.wall)
        return Cost(POINT_OVERHEAD + seconds + refinement,
                    f"exudyn from {self.first}: ~{self.element_steps:.3g} element-steps"
                    + (f", and up to {refinement:.3g} s refining" if refinement else ""))


def check_cost(case: Case, first: Discretisation, *, tau_max: float, post_lock_periods: float | None,
               full: bool, estimate: bool, allow_expensive: bool) -> float:
    """Refuse, before anything is built, a run Exudyn cannot count (more than 2^31 - 1 steps in one
    stage) or, unless ``allow_expensive``, one estimated beyond budget.COST_LIMIT element-steps:
    the answer's run and its companion (a refinement beyond them is bounded by tol.wall).
    Returns their element-steps."""
    runs = (first, first.coarser()) if estimate else (first,)
    costs = [estimated_cost(case, n_el=d.n_el, dtau=d.dtau, tau_max=tau_max, post_lock_periods=post_lock_periods,
                              full=full) for d in runs]
    steps, cost = max(c[1] for c in costs), sum(c[0] for c in costs)
    coordinates = 4 * (first.n_el + 1) * (2 if full else 1) + 3   # the booms' nodes and the hub, at most
    check_budget(steps, cost, coordinates, allow_expensive, step=f"dtau = {first.dtau:g}",
                   run=f"{first} up to tau_max = {tau_max:g}{', with the companion run' if estimate else ''}")
    return cost


def _answer(fine: Deployment, e: Errors | None, d: Discretisation, caveats, started) -> Deployment:
    info = {**fine.info, "companion": {"n_el": d.coarser().n_el, "dtau": d.coarser().dtau},
            "wall_time_total_s": time.perf_counter() - started}
    return replace(fine, errors=e, warnings=fine.warnings + tuple(caveats), info=info)
