"""The memo's claims checked against computations, the errata's consequences, and where the
one-mode model and the full model part.  Every value here is computed; the memo's values are its
text's words.  Verdict rules are stated in each claim (``rule``); a claim that does not agree
carries its cause (``Cause``): the memo is wrong, or the model cannot reach the claim, with the
evidence in numbers.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from functools import lru_cache, partial
from typing import Callable

import numpy as np
import scipy.linalg as sl

from ..case import Case, SIBoom
from ..examples import ShuttleArm
from ..reduced import beam_fe
from ..reduced import closed_form as cf
from ..reduced import postlock
from .engines import ExudynEngine, ReducedEngine
from . import figures

INF = math.inf


class Verdict(str, Enum):
    AGREES = "agrees"
    PARTLY = "partly"
    DISAGREES = "disagrees"


class Fault(str, Enum):
    """Whose is a disagreement."""

    MEMO = "the memo is wrong"                   # its claim does not hold for its (derived) equations
    MODEL = "the model cannot reach it"          # our computation cannot test the claim as stated


@dataclass(frozen=True)
class Cause:
    """Why a claim does not agree: whose fault, the evidence (numbers), the erratum that explains
    it (E1..E7 of docs/errata.md) if one does."""

    fault: Fault
    evidence: str
    erratum: str = ""

    def __str__(self) -> str:
        return f"{self.fault.value}" + (f" (errata {self.erratum})" if self.erratum else "") + f": {self.evidence}"


@dataclass(frozen=True)
class Claim:
    """One claim of the memo checked: our values, the rule, the verdict and, unless it agrees, its
    cause (a claim cannot be "partly" or "disagrees" without one)."""

    id: str
    claim: str
    memo: str
    ours: str
    verdict: Verdict
    rule: str
    warnings: str = ""
    cause: Cause | None = None

    def __post_init__(self):
        if (self.verdict is Verdict.AGREES) != (self.cause is None):
            raise ValueError(f"claim {self.id}: verdict {self.verdict.value} "
                             + ("without a cause" if self.cause is None else "with a cause"))

    def row(self) -> dict:
        """The claims table's row."""
        return {"id": self.id, "claim": self.claim, "memo": self.memo, "ours": self.ours,
                "verdict": self.verdict.value, "fault": self.cause.fault.value if self.cause else "",
                "erratum": self.cause.erratum if self.cause else "",
                "cause": self.cause.evidence if self.cause else "", "rule": self.rule, "warnings": self.warnings}


def _agree(ok: bool | None, partly: bool = False) -> Verdict:
    return Verdict.AGREES if ok else (Verdict.PARTLY if partly else Verdict.DISAGREES)


def _fmt(x) -> str:
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.4g}"


def _row(cid, claim, memo, ours: dict, verdict: Verdict, rule, warnings: str = "", *,
         cause: Callable[[], Cause]) -> Claim:
    """A Claim; ``cause`` (every claim gives one) says why it would not agree, asked only if it does not."""
    text = "; ".join(f"{k}: {_fmt(v) if not isinstance(v, str) else v}" for k, v in ours.items())
    return Claim(cid, claim, memo, text, verdict, rule, warnings, None if verdict is Verdict.AGREES else cause())


def _worst(ks, values):
    """(k, value) where |value| is largest (nan-safe), for a cause's evidence."""
    i = int(np.nanargmax(np.abs(values)))
    return ks[i], values[i]


def _combine(parts: list[tuple[Fault, str]], why: str = "") -> Cause:
    """One Cause of several parts, each of which alone fails the claim: the memo's fault if any part
    is, the evidence joined, then ``why`` (what explains the memo's parts) if there is one."""
    fault = Fault.MEMO if any(f is Fault.MEMO for f, _ in parts) else Fault.MODEL
    return Cause(fault, "; ".join(e for _, e in parts) + (f": {why}" if why and fault is Fault.MEMO else ""))


def _fragile(points: dict, models, where=lambda k: True) -> str:
    """The fragile first passages among the points a claim reads (docs/models.md: tau_D there may
    jump under a small change), as a sentence for the claim's warnings column."""
    parts = [f"{m} at k = " + ", ".join(f"{k:.3g}" for k in sorted(ks))
             for m in models if (ks := [k for k in points.get(m, []) if where(k)])]
    return "fragile first passage read: " + "; ".join(parts) if parts else ""


def _level_fragile(*pairs) -> str:
    """The same for single reduced solves (level, k)."""
    return _fragile({lev: [k] for lev, k in pairs if any(w.kind.value == "fragile-first-passage"
                                                         for w in _level(lev, k).warnings)},
                    [lev for lev, _ in pairs])


@lru_cache(maxsize=None)
def _level(level: str, k: float):
    """One reduced solve (m_T = 1, fixed hub), once per (level, k) however many claims use it."""
    return ReducedEngine(level)(Case(k))


def _level_at(level: str, k: float, field: str) -> float:
    r = _level(level, k)
    return getattr(r, field) if r.locked else math.nan


def claims(run, d56, d7, d8, d9, maps, fragile: dict | None = None) -> list[Claim]:
    """Every quantitative or qualitative claim of the memo's text, each with our values, a verdict,
    its cause where it does not agree, and a warning where it reads a fragile first passage
    (``fragile``: {model: [k]} of the figs 5-6 grid, from reproduce.fragile_points)."""
    fragile = fragile or {}
    td, wl, band_t, band_w = d56
    ks = np.array(run.plan.k_grid)
    big = run.plan.large_k
    rows = []
    # thresholds (m_R = inf, m_T = 1)
    memo = {key: m for key, m in maps.items() if key[0] in ("exudyn", "linear", "f4")}   # the claim's models
    onset = {n: m.get((INF, 1.0), math.nan) for (n, crit), m in memo.items() if crit == "deflection"}
    drop = {n: m.get((INF, 1.0), math.nan) for (n, crit), m in memo.items() if crit == "deploy_time"}
    scan = run.plan.map_scan
    # k* is the middle (in log k) of a bracket of one scan step halved by each bisection
    step = (scan[-1] / scan[0]) ** (1 / (len(scan) - 1))
    resolution = step ** (0.5 ** (run.plan.map_bisections + 1))

    def c1():
        out = {n: v for n, v in onset.items() if not 0.5 <= v <= 2}
        if not all(math.isfinite(v) for v in out.values()):
            return Cause(Fault.MODEL, f"no point of the scan k = {scan[0]:g}..{scan[-1]:g} is past the threshold for "
                         + ", ".join(n for n, v in out.items() if not math.isfinite(v)))
        text = ", ".join(f"{n} k* = {_fmt(v)}" for n, v in out.items())
        if all(0.5 / resolution <= v <= 2 * resolution for v in out.values()):
            return Cause(Fault.MODEL, f"{text}: within the search's resolution of the band 0.5..2 (k* known to a "
                         f"factor {resolution:.3g}: scan step {step:.3g}, {run.plan.map_bisections} bisections)")
        return Cause(Fault.MEMO, f"by the deflection the memo names, {text}: beyond a factor 2 of 1 (resolution "
                     f"{resolution:.3g}); the memo defines no threshold")

    rows.append(_row("C1", "A threshold value of k near one, beyond which the deflections become large and the "
                     "deployment time drops (m_T = 1, m_R = inf)", "about 1 (exact, linear and f4)",
                     {**{f"k* deflection, {n}": v for n, v in onset.items()},
                      **{f"k* deploy time, {n}": v for n, v in drop.items()}},
                     _agree(all(0.5 <= v <= 2 for v in onset.values()), any(0.5 <= v <= 2 for v in onset.values())),
                     "k* by deflection (|w/L| >= 0.25 at lock-up, the memo's words) within a factor 2 of 1 for "
                     "every model (partly: for some); k* by deployment time (tau_D < tau_Dr/2) shown beside", cause=c1))
    lin_td, lin_w = _level_at("linear", big, "tau_D"), abs(_level_at("linear", big, "w_lock"))
    rows.append(_row("C2", "Linear: tau_D decreases to about 0.2 as k grows (and not to zero)", "about 0.2",
                     {f"linear, k = {big:g}": lin_td}, _agree(abs(lin_td - 0.2) < 0.05), "|value - 0.2| < 0.05",
                     _level_fragile(("linear", big)),
                     cause=lambda: Cause(Fault.MEMO, f"the linear eqs (9)-(10) give tau_D = {_fmt(lin_td)} at "
                                         f"k = {big:g}, not about 0.2")))
    rows.append(_row("C3", "Linear: the tip deflection at lock-up limits to about 1.6 L", "about 1.6",
                     {f"linear, k = {big:g}": lin_w}, _agree(abs(lin_w - 1.6) < 0.05), "|value - 1.6| < 0.05",
                     cause=lambda: Cause(Fault.MEMO, f"eq (11) (corrected; as printed it has w(0) != 0) gives "
                                         f"|w/L| = {_fmt(lin_w)} at k = {big:g}", "E5")))
    f4_w = abs(_level_at("f4", big, "w_lock"))
    rows.append(_row("C4", "f4: the tip deflection approaches about 1.25 L as k becomes large", "about 1.25",
                     {f"f4, k = {big:g}": f4_w}, _agree(abs(f4_w - 1.25) < 0.05), "|value - 1.25| < 0.05",
                     _level_fragile(("f4", big)),
                     cause=lambda: Cause(Fault.MEMO, f"f4 with the derived (A10) gives |w/L| = {_fmt(f4_w)} at "
                                         f"k = {big:g}, with (A10) as printed "
                                         f"{_fmt(abs(_level_at('f4-printed', big, 'w_lock')))}", "E3")))
    f3_w = abs(_level_at("f3", big, "w_lock"))
    f3_100 = abs(_level_at("f3", 100.0, "w_lock"))
    rows.append(_row("C5", "f3: the tip deflection limits to about 1.2 L as k becomes very large", "about 1.2",
                     {"f3, k = 100": f3_100, f"f3, k = {big:g}": f3_w},
                     _agree(abs(f3_w - 1.2) < 0.05, abs(f3_100 - 1.2) < 0.1), "|value at large k - 1.2| < 0.05",
                     cause=lambda: Cause(Fault.MEMO, f"f3's equations, every term as derived (docs/errata.md), give "
                                         f"|w/L| = {_fmt(f3_100)} at k = 100 and {_fmt(f3_w)} at k = {big:g}: "
                                         f"{100 * (f3_w / 1.2 - 1):+.0f} % from the memo's 1.2, read off its fig 6b")))
    ex_w, ex_t = np.abs(band_w[3][-1]), band_t[3][-1]
    rows.append(_row("C6", "Exact: the tip deflection limits to L and tau_D goes to zero as k -> infinity",
                     "w -> L, tau_D -> 0", {f"Exudyn |w/L|, k = {ks[-1]:g}": ex_w,
                                           f"Exudyn tau_D, k = {ks[-1]:g}": ex_t,
                                           "spread of |w/L|": f"{_fmt(band_w[1][-1])}..{_fmt(band_w[2][-1])}"},
                     _agree(abs(ex_w - 1) < 0.1 and ex_t < 0.25, abs(ex_w - 1) < 0.2),
                     "|w/L - 1| < 0.1 and tau_D < 0.25 at the largest k computed",
                     _fragile(fragile, ["exudyn"], lambda k: k == ks[-1]),
                     cause=lambda: Cause(Fault.MODEL, f"a limit k -> inf, and the largest k computed is {ks[-1]:g}: "
                                         f"there |w/L| = {_fmt(ex_w)} (discretisations {_fmt(band_w[1][-1])}.."
                                         f"{_fmt(band_w[2][-1])}), tau_D = {_fmt(ex_t)}; at k = {ks[-2]:.3g} "
                                         f"|w/L| = {_fmt(float(np.abs(band_w[3][-2])))}")))
    f1_fail = [k for k, t in zip(ks, td["f1"]) if not math.isfinite(t) or t < math.pi / 4]
    f1_first = min(f1_fail) if f1_fail else math.nan
    f1_w = np.abs(wl["f1"])
    grows = [k for k in ks if k < f1_first]

    def c7():
        if not f1_fail:
            return Cause(Fault.MEMO, f"f1 (terms as derived) neither blows up nor drops on the grid up to "
                         f"k = {ks[-1]:g}")
        last_ok = max(grows) if grows else math.nan
        if grows and last_ok > 0.04:
            return Cause(Fault.MEMO, f"f1 (terms as derived) is still bounded at k = {last_ok:.3g} (|w/L| = "
                         f"{_fmt(float(f1_w[list(ks).index(last_ok)]))}), a factor {last_ok / 0.02:.3g} above the "
                         f"memo's 0.02; it blows up or drops from k = {f1_first:.3g}")
        if f1_first < 0.01:
            return Cause(Fault.MEMO, f"f1 blows up or drops already at k = {f1_first:.3g}, below the memo's 0.02/2")
        return Cause(Fault.MODEL, f"the k grid brackets f1's threshold only between {_fmt(last_ok)} and "
                     f"{f1_first:.3g} (grid step x{ks[1] / ks[0]:.3g})")

    rows.append(_row("C7", "f1: a much lower threshold, k = 0.02, beyond which the tip deflection grows without "
                     "bounds", "about 0.02", {"first k of the grid where f1 blows up or drops": f1_first,
                                             "largest |w/L| before it": float(np.nanmax(f1_w)) if grows else math.nan},
                     _agree(0.01 <= f1_first <= 0.04, 0.005 <= f1_first <= 0.1),
                     "within a factor 2 of 0.02 (partly: a factor 5); growth: f1 fails by blow-up", cause=c7))
    over = ks > 1
    f2_peak = float(np.nanmax(td["f2"][over])) if over.any() else math.nan
    rows.append(_row("C8", "f2: tau_D peaks at a large value after k = 1, then levels off higher than the rigid "
                     "value", "peak, then a level above pi/2", {"f2 peak tau_D (k > 1)": f2_peak,
                                                                 f"f2 tau_D at k = {ks[-1]:g}": td["f2"][-1]},
                     _agree(f2_peak > 2 * math.pi / 2 and math.pi / 2 < td["f2"][-1] < f2_peak),
                     "peak > 2 tau_Dr and tau_Dr < last value < peak", _fragile(fragile, ["f2"], lambda k: k > 1),
                     cause=lambda: Cause(Fault.MEMO, f"f2 (terms as derived) peaks at tau_D = {_fmt(f2_peak)} for "
                                         f"k > 1 and ends at {_fmt(td['f2'][-1])} (k = {ks[-1]:g}); pi/2 = 1.571")))
    f2_10, f2_100 = abs(_level_at("f2", 10.0, "w_lock")), abs(_level_at("f2", 100.0, "w_lock"))
    f2_big = abs(_level_at("f2", big, "w_lock"))
    rows.append(_row("C9", "f2: the tip deflection grows without bounds beyond k = 1", "unbounded",
                     {"f2 |w/L| at k = 10": f2_10, "k = 100": f2_100, f"k = {big:g}": f2_big},
                     _agree(f2_big > 2 * f2_100),
                     "|w/L| still growing: value at the largest k > 2 x value at k = 100",
                     cause=lambda: Cause(Fault.MEMO, f"f2 (terms as derived) levels off: |w/L| = {_fmt(f2_10)}, "
                                         f"{_fmt(f2_100)}, {_fmt(f2_big)} at k = 10, 100, {big:g} "
                                         f"({100 * (f2_big / f2_100 - 1):+.1f} % over the last two decades); it "
                                         "grows over the k <= 100 of fig 6b, which the memo read as unbounded")))
    f3_over = td["f3"][over & (ks <= 100)]
    rows.append(_row("C10", "f3: for k above 1, tau_D increases somewhat above the rigid value", "above pi/2",
                     {"f3 min tau_D (1 < k <= 100)": float(np.nanmin(f3_over)),
                      "max": float(np.nanmax(f3_over))}, _agree(bool(np.all(f3_over > math.pi / 2))),
                     "every f3 tau_D on the grid for 1 < k <= 100 above pi/2",
                     _fragile(fragile, ["f3"], lambda k: 1 < k <= 100),
                     cause=lambda: Cause(Fault.MEMO, f"f3 (terms as derived) reaches tau_D = "
                                         f"{_fmt(float(np.nanmin(f3_over)))} < pi/2 for 1 < k <= 100")))
    below = ks <= 0.5
    kb = ks[below]
    spread_t = band_t[2] - band_t[1]        # the Exudyn discretisations' spread of tau_D

    def exudyn_part(k, size, what):
        """(fault, evidence) of an Exudyn tau_D departure ``size`` at ``k``: the mesh's if its
        discretisations spread by half of it or more there, the physics' otherwise."""
        s = float(spread_t[list(ks).index(k)])
        if not s < size / 2:
            return Fault.MODEL, f"{what} at k = {k:.3g}, but its discretisations spread by {s:.3g} there"
        return Fault.MEMO, f"{what} at k = {k:.3g}, its discretisations within {s:.3g} there"

    dev = {m: float(np.nanmax(np.abs(td[m][below] - math.pi / 2)) / (math.pi / 2)) for m in ("linear", "f4")}
    dev["exudyn"] = float(np.nanmax(np.abs(band_t[3][below] - math.pi / 2)) / (math.pi / 2))

    def c11():
        parts = []
        for m, v in dev.items():
            if v < 0.05:
                continue
            y = band_t[3][below] if m == "exudyn" else td[m][below]
            k, d = _worst(kb, y - math.pi / 2)
            parts.append(exudyn_part(k, abs(d), f"Exudyn's tau_D departs from pi/2 by {100 * v:.3g} %")
                         if m == "exudyn" else
                         (Fault.MEMO, f"{m}'s own equations depart from pi/2 by {100 * v:.3g} % at k = {k:.3g}"))
        return _combine(parts, "the flexural ripple of theta (fig 4, one_mode_vs_full) makes the first passage "
                               "of pi/2 early or late by its amplitude, which grows with k")

    rows.append(_row("C11", "Below the threshold the deployment time is close to the rigid boom's (pi/2), "
                     "whatever the nonlinear terms", "close to pi/2",
                     {f"max rel. deviation, k <= 0.5, {m}": v for m, v in dev.items()},
                     _agree(all(v < 0.05 for v in dev.values()), all(v < 0.1 for v in dev.values())),
                     "max |tau_D - pi/2| / (pi/2) < 5 % over k <= 0.5 for linear, f4, Exudyn",
                     _fragile(fragile, ["linear", "f4", "exudyn"], lambda k: k <= 0.5), cause=c11))
    ex_mid = band_t[3]
    err = {m: float(np.nanmax(np.abs(td[m][below] - ex_mid[below]))) for m in ("linear", "f4")}

    def c12():
        parts = []
        for m, e in err.items():
            if e >= 0.05:
                k, _ = _worst(kb, td[m][below] - ex_mid[below])
                parts.append(exudyn_part(k, e, f"{m}'s tau_D differs from Exudyn's by {e:.3g}"))
        return _combine(parts, "the one-mode models' flexural ripple runs at another frequency than the full "
                               "model's (one_mode_vs_full), so their first passages of pi/2 differ by up to the "
                               "ripple's amplitude")

    rows.append(_row("C12", "The linear solution produces accurate deployment times (against the exact "
                     "solution), and f4 follows the exact solution closely", "close",
                     {"max |tau_D - Exudyn|, k <= 0.5, linear": err["linear"], "f4": err["f4"],
                      "max over all k, linear": float(np.nanmax(np.abs(td["linear"] - ex_mid))),
                      "max over all k, f4": float(np.nanmax(np.abs(td["f4"] - ex_mid)))},
                     _agree(max(err.values()) < 0.05, max(err.values()) < 0.1),
                     "max |difference| below the threshold (k <= 0.5) < 0.05 (partly < 0.1); the "
                     "differences above it are shown too", _fragile(fragile, ["linear", "f4", "exudyn"]), cause=c12))
    ex_w_all = np.abs(band_w[3])
    f4w_big, linw_big = abs(abs(wl["f4"][-1]) - ex_w_all[-1]), abs(abs(wl["linear"][-1]) - ex_w_all[-1])

    def c13():
        e4, el = abs(f4_w - 1), abs(lin_w - 1)      # against the exact limit w -> L (C6), at k = large_k
        if e4 < 0.5 * el:
            return Cause(Fault.MODEL, f"at the largest k computed ({ks[-1]:g}) Exudyn's |w/L| = {_fmt(ex_w_all[-1])} "
                         f"is short of its limit 1; against that limit (f4 {_fmt(f4_w)}, linear {_fmt(lin_w)} at "
                         f"k = {big:g}) the errors are {e4:.3g} and {el:.3g}, f4's {e4 / el:.2f} of linear's")
        return Cause(Fault.MEMO, f"f4's error {_fmt(f4w_big)} against linear's {_fmt(linw_big)} at k = {ks[-1]:g}, "
                     f"and {e4:.3g} against {el:.3g} in the limit")

    rows.append(_row("C13", "Above the threshold f4's tip deflection is much closer to the exact one than the "
                     "linear solution's", "f4 closer",
                     {f"| |w| f4 - |w| Exudyn | at k = {ks[-1]:g}": f4w_big, "linear": linw_big,
                      "max over the grid, f4": float(np.nanmax(np.abs(np.abs(wl["f4"]) - ex_w_all))),
                      "max over the grid, linear": float(np.nanmax(np.abs(np.abs(wl["linear"]) - ex_w_all)))},
                     _agree(f4w_big < 0.5 * linw_big, f4w_big < linw_big),
                     "at the largest k: f4's error < half the linear one (partly: smaller); the maxima over "
                     "the grid sit where the models' thresholds differ", _fragile(fragile, ["linear", "f4", "exudyn"]),
                     cause=c13))
    # damping, fig 8
    def rms_w(r):
        h = r.histories
        sel = h.tau > h.tau[-1] / 2
        return float(np.sqrt(np.mean(h.w[sel] ** 2)))
    att = {"f4": rms_w(d8["f4_d"]) / rms_w(d8["f4_0"]), "exudyn": rms_w(d8["ex_d"]) / rms_w(d8["ex_0"])}
    rows.append(_row("C14", "A root damper (2 %) attenuates the boom's flexural vibration during deployment "
                     "(k = 0.16)", "attenuates", {f"RMS w/L second half, damped/undamped, {m}": v
                                                  for m, v in att.items()},
                     _agree(all(v < 1 for v in att.values())), "ratio < 1 for f4 and Exudyn",
                     cause=lambda: Cause(Fault.MEMO, "the damped/undamped RMS ratio is "
                                         + ", ".join(f"{v:.3g} ({m})" for m, v in att.items() if v >= 1))))
    ksm, f4m, rigm, bandm = d9
    slope = float(np.polyfit(np.log(ksm), np.log(rigm), 1)[0])
    rows.append(_row("C15", "Under the rigid-deployment assumption the peak root moment is proportional to the "
                     "square root of the spring constant", "M_R ~ k^0.5", {"fitted exponent": slope},
                     _agree(abs(slope - 0.5) < 0.02), "|exponent - 0.5| < 0.02",
                     cause=lambda: Cause(Fault.MODEL, f"fitted exponent {slope:.4g}, where the law is exact for "
                                         "the rigid deployment (docs/errata.md, note): the modal series of eq (14) "
                                         "is cut off")))
    def frac_above(a, b):
        ok = np.isfinite(a) & np.isfinite(b)        # a failed point is left out, not counted as below
        return float(np.mean(a[ok] > b[ok])) if ok.any() else math.nan

    frac_f4 = frac_above(f4m, rigm)
    frac_ex = frac_above(bandm[3], rigm)

    def c16():
        parts = []
        if frac_f4 < 0.9:
            parts.append((Fault.MEMO, f"f4's own peak is below the rigid-deploy one at k = "
                          + ", ".join(f"{k:.3g}" for k, a, b in zip(ksm, f4m, rigm) if a <= b)))
        if frac_ex < 0.9:
            below = [(k, b - a, hi - lo) for k, a, b, lo, hi in zip(ksm, bandm[3], rigm, bandm[1], bandm[2]) if a <= b]
            beyond = [x for x in below if x[1] > x[2]]      # below by more than the discretisations' spread
            text = lambda xs: ", ".join(f"{d:.3g} at k = {k:.3g} (spread {s:.3g})" for k, d, s in xs)  # noqa: E731
            if 1 - len(beyond) / len(ksm) < 0.9:
                parts.append((Fault.MEMO, f"Exudyn's peak is below the rigid-deploy one by more than its "
                              f"discretisations' spread at {len(beyond)} of {len(ksm)} k: {text(beyond)}"))
            else:
                parts.append((Fault.MODEL, f"Exudyn's peak is below the rigid-deploy one within its "
                              f"discretisations' spread: {text(below)}"))
        return _combine(parts)

    rows.append(_row("C16", "Neglecting flexibility during deployment under-predicts the peak root moment "
                     "(nonconservative) for essentially all k", "flexible > rigid",
                     {"fraction of k with f4 > rigid": frac_f4, "Exudyn > rigid": frac_ex},
                     _agree(frac_f4 >= 0.9 and frac_ex >= 0.9, frac_f4 >= 0.9 or frac_ex >= 0.9),
                     "flexible peak above the rigid-deploy peak for >= 90 % of the k grid (f4 and Exudyn)", cause=c16))
    rms = ShuttleArm().boom()
    rows.append(_row("C17", "Shuttle RMS: a spring that swings the arm booms through 90 degrees in 15 s with a "
                     "32,000 lb payload has k = 0.10, an order below the threshold", "k = 0.10",
                     {"k from public RMS data (examples.ShuttleArm)": rms.case().k, "m_T": rms.case().m_T},
                     _agree(0.05 <= rms.case().k <= 0.2, 0.02 <= rms.case().k <= 0.5),
                     "within a factor 2 of 0.10 (partly: a factor 5); the wall and modulus are estimates",
                     cause=lambda: Cause(Fault.MODEL, f"k = {rms.case().k:.3g} from public arm data with an "
                                         "estimated wall and modulus (examples.ShuttleArm); the memo's data are "
                                         "not given")))
    tr = d7[0]
    rows.append(_row("C18", "Rigid deployment time depends only on the two mass ratios (fig 7), and approaches "
                     "pi/2 as m_R grows", "pi/2 for m_R -> inf",
                     {f"tau_Dr(m_R = {run.plan.m_R_grid[-1]:g}, m_T = {mt:g})": v[-1] for mt, v in tr.items()},
                     _agree(all(abs(v[-1] - math.pi / 2) < 0.03 for v in tr.values())),
                     "within 0.03 of pi/2 at the largest m_R",
                     cause=lambda: Cause(Fault.MODEL, f"a limit m_R -> inf, and the largest m_R computed is "
                                         f"{run.plan.m_R_grid[-1]:g}: tau_Dr there "
                                         + ", ".join(f"{_fmt(v[-1])} (m_T = {mt:g})" for mt, v in tr.items()))))
    return rows


def errata_consequences() -> list[dict]:
    """The numerical consequence of each erratum of docs/errata.md, computed."""
    rows = []
    b = ShuttleArm().boom()
    c = SIBoom(**{**b.__dict__, "c": 0.02 * 2 * math.sqrt(b.kbar * b.J)})
    printed_si = c.c * c.omega_p / (2 * math.sqrt(c.kbar))
    printed_g = (c.c * 1e7) * c.omega_p / (2 * math.sqrt(c.kbar * 1e7))   # the same boom in g, cm
    rows.append({"erratum": "E1 zeta", "quantity": "printed zeta for a 2 % damper (RMS boom), SI vs g-cm-s units",
                 "printed": f"{printed_si:.4g} vs {printed_g:.4g}", "derived": f"{c.case().zeta:.4g} in any units"})
    big = Case(1e6)
    w1, _ = cf.coupled_frequencies(big)
    rows.append({"erratum": "E2 eq (6)", "quantity": "omega_1 / omega_w at k = 1e6 (should tend to 1)",
                 "printed": f"{w1 / math.sqrt(3 / big.k):.6f}", "derived": f"{w1 / cf.uncoupled_frequencies(big)[2]:.6f}"})
    for k in (1.0, 10.0):
        a, p = _level("f4", k), _level("f4-printed", k)
        rows.append({"erratum": "E3 (A10)", "quantity": f"f4 tau_D, w_lock at k = {k:g}",
                     "printed": f"{p.tau_D:.5f}, {p.w_lock:.4f}", "derived": f"{a.tau_D:.5f}, {a.w_lock:.4f}"})
    for m_R in (0.1, 1.0):
        case = Case(1.0, m_R=m_R)
        p = ReducedEngine("rigid-printed")(case)
        rows.append({"erratum": "E4 eq (7)", "quantity": f"rigid tau_D, m_R = {m_R:g}, m_T = 1",
                     "printed": f"{p.tau_D:.5f}", "derived": f"{cf.rigid_lock(case).tau_D:.5f}"})
    sol = cf.LinearSolution.of(Case(1.0))
    rows.append({"erratum": "E5 eq (11)", "quantity": "w/L at tau = 0 (must be 0), k = 1",
                 "printed": f"{float(sol.printed_w(0.0)):.4g}", "derived": f"{float(sol.w(0.0)):.2g}"})
    for z in (0.02, 0.2):
        rows.append({"erratum": "E6 eq (8)", "quantity": f"rigid tau_D, zeta = {z:g}",
                     "printed": f"{cf.printed_rigid_tau_D(z):.5f}", "derived": f"{cf.rigid_tau_D(z):.5f}"})
    k = 0.1
    for m_R in (INF, 1.0):
        scale = math.sqrt(Case(k, m_R=m_R).H1 / k)
        md = postlock.modes(Case(k, m_R=m_R), 3)
        K, M = beam_fe.matrices(-m_R / 2, -0.5, 200)
        lam = np.sort(sl.eig(K, M, right=False).real)
        growth = math.sqrt(-lam[0]) * scale if lam[0] < 0 else 0.0
        rows.append({"erratum": "E7 eq (14) BCs", "quantity": f"post-lock modes, k = 0.1, m_T = 1, m_R = {m_R:g}",
                     "printed": f"unstable: W grows as exp({growth:.4g} tau)" if growth else "stable",
                     "derived": "omega = " + ", ".join(f"{w:.5g}" for w in md.omega)})
    return rows


def one_mode_vs_full(run):
    """Where the memo's one-mode model and the full model part: the phase of the flexural ripple at
    lock-up.  The ripple theta - theta_rigid of f4 and Exudyn, their dominant frequencies (FFT),
    and the one-mode omega_2 of eq (13)."""
    rows, curves = [], []
    n, dt = run.plan.exudyn[-1]
    f4, ex = ReducedEngine("f4"), ExudynEngine(n, dt, estimate=False)
    ks = ((0.1, "-"), (0.5, "--"))
    runs = iter(run.deployments([(e, Case(k, zeta=0.0)) for k, _ in ks for e in (f4, ex)]))
    for k, style in ks:
        case = Case(k, zeta=0.0)
        pair = {"f4": next(runs), "exudyn": next(runs)}
        row = {"k": k, "omega_2_one_mode": cf.coupled_frequencies(case)[1]}
        for name, r in pair.items():
            h = r.histories
            t = np.linspace(0, h.tau[-1], 4096)
            ripple = np.interp(t, h.tau, h.theta) - cf.rigid_theta(t, 0.0)
            spec = np.abs(np.fft.rfft((ripple - ripple.mean()) * np.hanning(len(t)), 16 * len(t)))
            freq = np.fft.rfftfreq(16 * len(t), t[1] - t[0]) * 2 * math.pi
            sel = freq > 2.0                  # above the pendulum mode
            row[f"ripple_omega_{name}"] = float(freq[sel][np.argmax(spec[sel])])
            row[f"tau_D_{name}"] = r.tau_D
            row[f"w_lock_{name}"] = r.w_lock
            row[f"ripple_at_lock_{name}"] = float(ripple[-1])
            curves.append((f"{name}, k = {k:g}", t, ripple, {"color": figures.COLORS[name], "ls": style,
                                                              "lw": 1.0}))
        row["phase_drift_at_lock_rad"] = (row["ripple_omega_f4"] - row["ripple_omega_exudyn"]) * row["tau_D_f4"]
        rows.append(row)
    run.save(partial(figures.histories, r"One-mode ($f_4$) against full (Exudyn): flexural ripple of $\theta$", curves,
                               ylabel=r"$\theta - \theta_{rigid}$ [rad]",
                               hline=(0.0, "rigid boom (no ripple)")), "one_mode_vs_full",
             "Beyond the memo: the ripple theta - theta_rigid of the one-mode f4 model and of Exudyn "
             f"(n_el = {n}, dtau = {dt:g}); their frequencies differ, so the phase at lock-up differs")
    run.table(rows, "one_mode_vs_full", "One-mode model against the full model: ripple frequency and phase at lock-up",
              {"exudyn": [n, dt]})
    return rows
