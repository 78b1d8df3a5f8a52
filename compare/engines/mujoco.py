"""MuJoCo as a built-in engine (word ``mujoco``): the shell around the segment chain of
compare/engines/mujoco_chain.py, its options, check, cost and the run that makes a Deployment.

Imported only when the word ``mujoco`` is used (``pip install 'boomdeploy[mujoco]'``).  This is
also the adapter to copy for an engine of your own (docs/engines.md).

N, the elastic hinges: by k (``default_hinges``; the measurements that chose it are in
docs/mujoco.md).  The RK4 step dt: 1e-4, or less where the chain's highest frequency needs it,
dt omega_max <= STABILITY = 0.25 (omega_max is the chain's top frequency linearised at rest; the
moving chain was found unstable at dt omega_max = 0.5 (N = 40) although RK4's linear limit is
2.83).  A step the energy check finds unstable (``UnstableStep``) halves the default step and
runs again, at most MAX_HALVINGS times; a step the caller chose is kept, and the run is then
FAILED.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace

from ...case import Case, ParameterError, check_tau_max, positive, rigid_tau_D
from ...cost import Cost, rayleigh_frequency
from ...result import Deployment, Failure, RunFailure, Status, check_lock_rate, check_periods, check_window, \
    fragile_passage
from .base import build_version, engine_key
from .mujoco_chain import Chain, States, UnstableStep, captured_warnings, deploy_phase, post_lock_phase

DT_MAX = 1e-4          # default step cap [tau]: agreed with Exudyn to 3e-4 in tau_D at N = 20 (issue 12)
STABILITY = 0.25       # dt * omega_max at most this: measured (k = 1, zeta = 0.05, free hub), the moving chain
                       # blew up at 0.82 (N = 32) and 0.5 (N = 40), ran at 0.57 (N = 32) and 0.26 (N = 40),
                       # far below RK4's linear limit 2.83 (omega_max is linearised at rest; the energy check
                       # in deploy_phase catches what this bound misses)
LOCK_RESOLUTION = 1e-6  # theta' at a crossing below which the crossing time is set by round-off
MAX_HALVINGS = 3      # of the default step, when the energy grows (UnstableStep)
TAU_LIMIT_FLOOR = 10.0  # no-lock-up limit at least this (as the Exudyn model: models/accuracy.py)
MAX_HINGES = 490       # the MJCF nests a body per hinge, and MuJoCo's XML parser (tinyxml2) takes at most
                       # 500 levels: 494 hinges parse with a fixed hub and a tip mass, 495 do not; a free hub
                       # and the tip body add one level each (n = 1e8 ended in a RecursionError)
K_MAX = 1000.0         # the stiffest spring answered, as the full model's (models/accuracy.py K_MAX): the root's
                       # bending layer grows sharper with k (default_hinges: at k = 30 the peak curvature still grows
                       # with N); the same bound keeps the engines comparable
SECONDS_PER_HINGE_STEP = 1e-6   # CPU s of one RK4 step per hinge (0.86-1.5 us at n = 20, 40: bench/bench_cost.py)


def default_hinges(k: float) -> int:
    """The default N for stiffness parameter k: 20 below k = 1, 40 up to k = 3, 60 above.

    At large k the root spring bends the boom in a layer at the root that fewer hinges do not
    resolve (the order in N looks like 1 there, 2 beyond), and the post-lock peak root moment
    converges at order 1, hence 40 from k = 1 on; large N is cheap at large k (the top frequency,
    which sets the step, is ~ N^2 / sqrt(k)).  The measurements: docs/mujoco.md, "Convergence in N and dt"."""
    return 20 if k < 1.0 else 40 if k <= 3.0 else 60


@dataclass(frozen=True)
class MujocoEngine:
    """The half model on MuJoCo: ``n`` elastic hinges (n + 1 segments; None: ``default_hinges(k)``),
    times 2**``refinement``; RK4 step ``dt`` (None: min(1e-4, STABILITY / omega_max)), no lock-up
    by ``tau_max`` is NO_LOCKUP (None: the project's convention, Case.tau_limit(TAU_LIMIT_FLOOR)),
    histories every ``dtau_out``."""

    n: int | None = None
    dt: float | None = None
    tau_max: float | None = None
    dtau_out: float = 2e-3
    post_lock_periods: float | None = None
    wall_limit: float = 600.0
    refinement: int = 0

    def __post_init__(self):
        if self.n is not None and (isinstance(self.n, bool) or not isinstance(self.n, int) or self.n < 2):
            raise ParameterError(f"n (elastic hinges of the mujoco chain) must be a whole number >= 2, got {self.n!r}")
        if self.n is not None and self.n > MAX_HINGES:
            raise ParameterError(f"n (elastic hinges of the mujoco chain) must be at most {MAX_HINGES}, got {self.n}: "
                                 "MuJoCo's model file nests a body per hinge, and its parser takes 500 levels")
        if isinstance(self.refinement, bool) or not isinstance(self.refinement, int) or self.refinement < 0:
            raise ParameterError(f"refinement must be a whole number >= 0, got {self.refinement!r}")
        if self.dt is not None:
            positive("dt", self.dt)
        if self.tau_max is not None:
            check_tau_max("tau_max", self.tau_max)
        positive("dtau_out", self.dtau_out)
        if self.tau_max is not None and self.tau_max < 2 * self.dtau_out:   # a history of one sample
            raise ParameterError(f"tau_max must be at least twice the histories' spacing dtau_out = {self.dtau_out:g}, "
                                 f"got {self.tau_max:g}")
        positive("wall_limit", self.wall_limit)
        if self.post_lock_periods is not None:
            check_periods("post_lock_periods", self.post_lock_periods)

    @classmethod
    def from_options(cls, post_lock_periods=None, **options) -> "MujocoEngine":
        """Deprecated alias, issue 23: get_engine of the word ``mujoco`` with these options."""
        from ...words import EngineWord, Kind
        from .registry import get_engine

        word = EngineWord("mujoco", Kind.BUILTIN, tuple(options.items()))
        return get_engine(word, post_lock_periods=post_lock_periods)

    @property
    def name(self) -> str:
        return "mujoco"

    @property
    def version(self) -> str:
        import mujoco

        return build_version("mujoco", mujoco.__version__)

    @property
    def key(self) -> str:
        options = {"n": self.n, "dt": self.dt, "tau_max": self.tau_max, "dtau_out": self.dtau_out,
                   "post_lock_periods": self.post_lock_periods, "refinement": self.refinement}
        return engine_key(self.name, options, self.version)

    def refined(self) -> "MujocoEngine":
        """Twice the hinges (n, or the default's refinement); the step a quarter (the chain's top
        frequency grows as n^2)."""
        dt = None if self.dt is None else self.dt / 4
        if self.n is not None:
            return replace(self, n=2 * self.n, dt=dt)
        return replace(self, refinement=self.refinement + 1, dt=dt)

    def hinges(self, case: Case) -> int:
        """N for ``case``: n, or default_hinges(k), times 2**refinement."""
        return (default_hinges(case.k) if self.n is None else self.n) * 2 ** self.refinement

    def check(self, case: Case) -> None:
        """A chain MuJoCo cannot read (more than MAX_HINGES hinges, refinement included), or a step
        dt beyond RK4's stability limit for it."""
        if self.hinges(case) > MAX_HINGES:
            raise ParameterError(f"the mujoco chain would have {self.hinges(case)} hinges (refinement "
                                 f"{self.refinement}), more than the {MAX_HINGES} MuJoCo's model file can nest")
        if self.post_lock_periods is not None:
            check_window(case, self.post_lock_periods)
        if case.k > K_MAX:
            raise ParameterError(f"k = {case.k:g} is above what the mujoco chain answers (k <= {K_MAX:g}, as the full "
                                 "model: the release bends the root in a layer the chains do not resolve)")
        try:
            self.step(case)
        except RunFailure as err:         # the run would fail on its first step: the option is wrong
            raise ParameterError(err.reason) from None
        except ValueError as err:         # MuJoCo's compiler refused the model (masses below mjMINVAL, ...)
            raise ParameterError(f"MuJoCo cannot model k = {case.k:g}, m_T = {case.m_T:g}, m_R = {case.m_R:g}: "
                                 f"{str(err).splitlines()[0]} (its scaled masses are k / H_1 times the segments' "
                                 "lengths)") from None

    def cost(self, case: Case) -> Cost:
        """RK4 steps to LOCK_FACTOR rigid lock-up times (or tau_max), then the post-lock window."""
        from ...reduced.cost import LOCK_FACTOR

        self.check(case)
        h = self.step(case)     # builds the chain again: a few ms, against a run of seconds
        tau_max = case.tau_limit(TAU_LIMIT_FLOOR) if self.tau_max is None else self.tau_max
        tau = min(tau_max, LOCK_FACTOR * rigid_tau_D(case.zeta))
        if self.post_lock_periods is not None:
            tau += self.post_lock_periods * 2 * math.pi / rayleigh_frequency(case)
        n = self.hinges(case)
        return Cost.of_steps(tau / h, n * SECONDS_PER_HINGE_STEP, f"mujoco with {n} hinges: ~{tau / h:.3g} RK4 steps")

    def step(self, case: Case) -> float:
        """The RK4 step for ``case``: dt, or min(DT_MAX, STABILITY / omega_max)."""
        omega_max = float(Chain.build(case, self.hinges(case), DT_MAX).frequencies()[-1])
        if self.dt is None:
            return min(DT_MAX, STABILITY / omega_max)
        if self.dt * omega_max > 2.8:
            raise RunFailure(Failure.SOLVER, f"dt = {self.dt:g} is beyond RK4's stability limit for this chain "
                                             f"(omega_max = {omega_max:.4g}: dt must be < {2.8 / omega_max:.3g})")
        return self.dt

    def __call__(self, case: Case) -> Deployment:
        start = time.perf_counter()
        deadline = start + self.wall_limit
        info = {"n": self.hinges(case), "integrator": "RK4"}
        with captured_warnings() as said:
            try:
                fields = self._run(case, info, deadline)
            except RunFailure as err:
                reason = err.reason + (f" (MuJoCo: {said[-1].strip()})" if said else "")
                fields = {"status": Status.FAILED, "reason": reason, "failure": err.failure,
                          "histories": err.histories}
        info["wall_time_s"] = time.perf_counter() - start
        return Deployment(case=case, model=self.name, info=info, **fields)

    def _run(self, case: Case, info: dict, deadline: float) -> dict:
        if self.post_lock_periods is not None:
            check_window(case, self.post_lock_periods)
        dt = self.step(case)
        tau_max = case.tau_limit(TAU_LIMIT_FLOOR) if self.tau_max is None else self.tau_max
        for halving in range(MAX_HALVINGS + 1):   # a chosen step that breaks the energy law is halved
            info["dt"], info["dt_halvings"] = dt, halving
            ch = Chain.build(case, self.hinges(case), dt)
            try:
                hist, lock = deploy_phase(ch, tau_max, self.dtau_out, deadline)
                break
            except UnstableStep:
                if self.dt is not None or halving == MAX_HALVINGS:    # a step the caller chose is kept
                    raise
                dt /= 2
        if lock is None:
            return {"status": Status.NO_LOCKUP, "reason": f"theta stayed below pi/2 up to tau_max = {tau_max:g}",
                    "histories": hist}
        tau_D, theta, v, w = (float(getattr(hist, f)[-1]) for f in ("tau", "theta", "v", "w"))
        theta_dot = float(lock[States(ch).qvel][ch.dof_index("theta")])
        info["lockup_residual"] = theta - math.pi / 2
        check_lock_rate(theta_dot, LOCK_RESOLUTION)
        scalars = {"tau_D": tau_D, "w_lock": w, "theta_dot_lock": theta_dot, "v_lock": v}
        pl = None
        if self.post_lock_periods is not None:
            try:
                pl = post_lock_phase(case, ch.n, dt, ch, lock, self.post_lock_periods, deadline)
            except RunFailure as err:     # the deployment stands; what failed came after it
                return {"status": Status.FAILED, "reason": f"post-lock-up: {err.reason}", "failure": err.failure,
                        **scalars, "histories": hist}
        caveat = fragile_passage(hist)
        return {"status": Status.LOCKED, "reason": f"theta reached pi/2 at tau = {tau_D:.12g}", **scalars,
                "histories": hist, "post_lock": pl, "warnings": () if caveat is None else (caveat,)}
