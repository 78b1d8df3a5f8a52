"""The evidence the claims are checked on: typed records of what the stages computed (figs 5-9, the
threshold maps, the reduced levels' limits at large k, the Shuttle arm's k), gathered once.

Each claim (compare/reproduce/claims.py) reads only these records, so a test can check a claim on
a small synthetic record of its own; ``Evidence.gather`` builds the real one from a run's stages.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ...case import Case
from ...result import Concern, Deployment
from ..engines import ReducedEngine


@dataclass(frozen=True, eq=False)
class Band:
    """One quantity of the Exudyn runs against k: its spread (lo, hi) over the plan's
    discretisations and the finest one's value (nan where a run did not lock)."""

    k: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    finest: np.ndarray

    def magnitude(self) -> "Band":
        """The band of the quantity's absolute value (|w/L|: the memo plots magnitudes)."""
        lo, hi = np.sort(np.abs(np.array([self.lo, self.hi])), axis=0)
        return Band(self.k, lo, hi, np.abs(self.finest))

    @property
    def spread(self) -> np.ndarray:
        return self.hi - self.lo


@dataclass(frozen=True, eq=False)
class Deployments:
    """Figs 5-6 (m_T = 1, m_R = inf): tau_D and |w/L| at lock-up on the k grid for each memo level,
    the Exudyn bands (tau_D; |w/L|), and ``fragile``: {engine: k of the grid whose first passage
    is fragile} (the reduced levels and Exudyn's finest discretisation)."""

    k: np.ndarray
    tau_D: dict[str, np.ndarray]
    w_lock: dict[str, np.ndarray]
    exudyn_tau_D: Band
    exudyn_w_lock: Band
    fragile: dict[str, list[float]] = field(default_factory=dict)


@dataclass(frozen=True)
class RigidTimes:
    """Fig 7: the rigid boom's tau_Dr (derived eq 7) on the m_R grid, for each m_T."""

    m_R: tuple
    tau_Dr: dict[float, list[float]]


@dataclass(frozen=True)
class Damping:
    """Fig 8 (k = 0.16): RMS of w/L over the second half of the deployment, damped (2 %) over
    undamped, per engine."""

    attenuation: dict[str, float]

    @classmethod
    def of(cls, runs: dict[str, tuple[Deployment, Deployment]]) -> "Damping":
        """From {engine: (undamped, damped)} deployments with histories."""
        return cls({name: _rms_w(damped) / _rms_w(undamped) for name, (undamped, damped) in runs.items()})


def _rms_w(r: Deployment) -> float:
    h = r.histories
    sel = h.tau > h.tau[-1] / 2
    return float(np.sqrt(np.mean(h.w[sel] ** 2)))


@dataclass(frozen=True, eq=False)
class Moments:
    """Fig 9: the peak post-lock-up root moment on its k grid, flexible deployment (f4), rigid
    deployment then flexible, and the Exudyn band."""

    k: np.ndarray
    f4: np.ndarray
    rigid: np.ndarray
    exudyn: Band


@dataclass(frozen=True)
class Thresholds:
    """The threshold maps {(engine, criterion): {(m_R, m_T): k*}} and the search that found them
    (its log-k scan, bisections)."""

    maps: dict
    scan: tuple
    bisections: int

    def at(self, criterion: str, cell=(math.inf, 1.0), engines=("exudyn", "linear", "f4")) -> dict[str, float]:
        """{engine: k*} of one criterion in one cell (nan where the map has none), for ``engines``."""
        return {n: m.get(cell, math.nan) for (n, crit), m in self.maps.items() if n in engines and crit == criterion}

    @property
    def step(self) -> float:
        """The scan's factor from one k to the next."""
        return (self.scan[-1] / self.scan[0]) ** (1 / (len(self.scan) - 1))

    @property
    def resolution(self) -> float:
        """The factor to which k* is known: the middle (in log k) of a scan step halved by each bisection."""
        return self.step ** (0.5 ** (self.bisections + 1))


@dataclass(frozen=True)
class LevelPoint:
    """One reduced solve (m_T = 1, fixed hub): tau_D, w/L at lock-up (nan unless it locked) and
    whether its first passage is fragile."""

    tau_D: float
    w_lock: float
    fragile: bool = False

    @classmethod
    def of(cls, r: Deployment) -> "LevelPoint":
        nan = math.nan
        return cls(r.tau_D if r.locked else nan, r.w_lock if r.locked else nan,
                   any(w.kind is Concern.FRAGILE_PASSAGE for w in r.warnings))


@lru_cache(maxsize=None)
def solve(level: str, k: float) -> Deployment:
    """One reduced solve (m_T = 1, fixed hub), once per (level, k) however many readers use it."""
    return ReducedEngine(level)(Case(k))


@dataclass(frozen=True)
class Limits:
    """The reduced levels' answers at single k (``large_k``: the plan's "k -> infinity"):
    {(level, k): LevelPoint}."""

    large_k: float
    points: dict

    WANTED = (("linear", None), ("f4", None), ("f4-printed", None), ("f3", None), ("f3", 100.0),
              ("f2", 10.0), ("f2", 100.0), ("f2", None))
    """The (level, k) the claims read; None: large_k."""

    @classmethod
    def solve(cls, large_k: float) -> "Limits":
        pairs = [(level, large_k if k is None else k) for level, k in cls.WANTED]
        return cls(large_k, {(level, k): LevelPoint.of(solve(level, k)) for level, k in pairs})

    def __call__(self, level: str, k: float | None = None) -> LevelPoint:
        """The point of ``level`` at ``k`` (None: large_k)."""
        return self.points[(level, self.large_k if k is None else k)]


@dataclass(frozen=True)
class Evidence:
    """Everything the claims read."""

    deployments: Deployments
    rigid: RigidTimes
    damping: Damping
    moments: Moments
    thresholds: Thresholds
    limits: Limits
    shuttle_k: float
    shuttle_m_T: float

    @classmethod
    def gather(cls, large_k: float, **computed) -> "Evidence":
        """A run's evidence: the stages' records (``computed``: deployments, rigid, damping, moments,
        thresholds), the levels' single solves at ``large_k`` and the Shuttle arm's case."""
        from ...examples import ShuttleArm

        arm = ShuttleArm().boom().case()
        return cls(limits=Limits.solve(large_k), shuttle_k=arm.k, shuttle_m_T=arm.m_T, **computed)


def fragile_text(points: dict, models, where=lambda k: True) -> str:
    """The fragile first passages among the points a claim reads ({model: [k]}; docs/models.md:
    tau_D there may jump under a small change), as a sentence for the claim's warnings column."""
    parts = [f"{m} at k = " + ", ".join(f"{k:.3g}" for k in sorted(ks))
             for m in models if (ks := [k for k in points.get(m, []) if where(k)])]
    return "fragile first passage read: " + "; ".join(parts) if parts else ""
