"""Claims C1-C10: the threshold near k = 1, and the limits and shapes of each level's tau_D and
w/L at lock-up as k grows (figs 5-6; the levels' single solves at large k)."""
from __future__ import annotations

import math

import numpy as np

from .evidence import Evidence, fragile_text
from .verdict import Cause, Fault, Finding, agree, claim, fmt


def limits_fragile(e: Evidence, *pairs) -> str:
    """The fragile first passages among single reduced solves (level, k; None: large k)."""
    at = {lev: e.limits.large_k if k is None else k for lev, k in pairs}
    return fragile_text({lev: [k] for lev, k in at.items() if e.limits(lev, k).fragile}, list(at))


@claim("C1", "A threshold value of k near one, beyond which the deflections become large and the deployment "
       "time drops (m_T = 1, m_R = inf)", "about 1 (exact, linear and f4)",
       "k* by deflection (|w/L| >= 0.25 at lock-up, the memo's words) within a factor 2 of 1 for every model "
       "(partly: for some); k* by deployment time (tau_D < tau_Dr/2) shown beside")
def threshold_near_one(e: Evidence) -> Finding:
    t = e.thresholds
    onset, drop = t.at("deflection"), t.at("deploy_time")
    scan, step, resolution = t.scan, t.step, t.resolution

    def cause():
        out = {n: v for n, v in onset.items() if not 0.5 <= v <= 2}
        if not all(math.isfinite(v) for v in out.values()):
            return Cause(Fault.MODEL, f"no point of the scan k = {scan[0]:g}..{scan[-1]:g} is past the threshold for "
                         + ", ".join(n for n, v in out.items() if not math.isfinite(v)))
        text = ", ".join(f"{n} k* = {fmt(v)}" for n, v in out.items())
        if all(0.5 / resolution <= v <= 2 * resolution for v in out.values()):
            return Cause(Fault.MODEL, f"{text}: within the search's resolution of the band 0.5..2 (k* known to a "
                         f"factor {resolution:.3g}: scan step {step:.3g}, {t.bisections} bisections)")
        return Cause(Fault.MEMO, f"by the deflection the memo names, {text}: beyond a factor 2 of 1 (resolution "
                     f"{resolution:.3g}); the memo defines no threshold")

    return Finding({**{f"k* deflection, {n}": v for n, v in onset.items()},
                    **{f"k* deploy time, {n}": v for n, v in drop.items()}},
                   agree(all(0.5 <= v <= 2 for v in onset.values()), any(0.5 <= v <= 2 for v in onset.values())),
                   cause)


@claim("C2", "Linear: tau_D decreases to about 0.2 as k grows (and not to zero)", "about 0.2", "|value - 0.2| < 0.05")
def linear_tau_D_limit(e: Evidence) -> Finding:
    big, lin_td = e.limits.large_k, e.limits("linear").tau_D
    return Finding({f"linear, k = {big:g}": lin_td}, agree(abs(lin_td - 0.2) < 0.05),
                   lambda: Cause(Fault.MEMO, f"the linear eqs (9)-(10) give tau_D = {fmt(lin_td)} at k = {big:g}, "
                                 "not about 0.2"), limits_fragile(e, ("linear", None)))


@claim("C3", "Linear: the tip deflection at lock-up limits to about 1.6 L", "about 1.6", "|value - 1.6| < 0.05")
def linear_w_limit(e: Evidence) -> Finding:
    big, lin_w = e.limits.large_k, abs(e.limits("linear").w_lock)
    return Finding({f"linear, k = {big:g}": lin_w}, agree(abs(lin_w - 1.6) < 0.05),
                   lambda: Cause(Fault.MEMO, f"eq (11) (corrected; as printed it has w(0) != 0) gives "
                                 f"|w/L| = {fmt(lin_w)} at k = {big:g}", "E5"))


@claim("C4", "f4: the tip deflection approaches about 1.25 L as k becomes large", "about 1.25",
       "|value - 1.25| < 0.05")
def f4_w_limit(e: Evidence) -> Finding:
    big, f4_w = e.limits.large_k, abs(e.limits("f4").w_lock)
    return Finding({f"f4, k = {big:g}": f4_w}, agree(abs(f4_w - 1.25) < 0.05),
                   lambda: Cause(Fault.MEMO, f"f4 with the derived (A10) gives |w/L| = {fmt(f4_w)} at k = {big:g}, "
                                 f"with (A10) as printed {fmt(abs(e.limits('f4-printed').w_lock))}", "E3"),
                   limits_fragile(e, ("f4", None)))


@claim("C5", "f3: the tip deflection limits to about 1.2 L as k becomes very large", "about 1.2",
       "|value at large k - 1.2| < 0.05")
def f3_w_limit(e: Evidence) -> Finding:
    big = e.limits.large_k
    f3_w, f3_100 = abs(e.limits("f3").w_lock), abs(e.limits("f3", 100.0).w_lock)
    return Finding({"f3, k = 100": f3_100, f"f3, k = {big:g}": f3_w},
                   agree(abs(f3_w - 1.2) < 0.05, abs(f3_100 - 1.2) < 0.1),
                   lambda: Cause(Fault.MEMO, f"f3's equations, every term as derived (docs/errata.md), give "
                                 f"|w/L| = {fmt(f3_100)} at k = 100 and {fmt(f3_w)} at k = {big:g}: "
                                 f"{100 * (f3_w / 1.2 - 1):+.0f} % from the memo's 1.2, read off its fig 6b"))


@claim("C6", "Exact: the tip deflection limits to L and tau_D goes to zero as k -> infinity", "w -> L, tau_D -> 0",
       "|w/L - 1| < 0.1 and tau_D < 0.25 at the largest k computed")
def exact_limits(e: Evidence) -> Finding:
    d = e.deployments
    ks, band_w = d.k, d.exudyn_w_lock
    ex_w, ex_t = np.abs(band_w.finest[-1]), d.exudyn_tau_D.finest[-1]
    return Finding({f"Exudyn |w/L|, k = {ks[-1]:g}": ex_w, f"Exudyn tau_D, k = {ks[-1]:g}": ex_t,
                    "spread of |w/L|": f"{fmt(band_w.lo[-1])}..{fmt(band_w.hi[-1])}"},
                   agree(abs(ex_w - 1) < 0.1 and ex_t < 0.25, abs(ex_w - 1) < 0.2),
                   lambda: Cause(Fault.MODEL, f"a limit k -> inf, and the largest k computed is {ks[-1]:g}: "
                                 f"there |w/L| = {fmt(ex_w)} (discretisations {fmt(band_w.lo[-1])}.."
                                 f"{fmt(band_w.hi[-1])}), tau_D = {fmt(ex_t)}; at k = {ks[-2]:.3g} "
                                 f"|w/L| = {fmt(float(np.abs(band_w.finest[-2])))}"),
                   fragile_text(d.fragile, ["exudyn"], lambda k: k == ks[-1]))


@claim("C7", "f1: a much lower threshold, k = 0.02, beyond which the tip deflection grows without bounds",
       "about 0.02", "within a factor 2 of 0.02 (partly: a factor 5); growth: f1 fails by blow-up")
def f1_threshold(e: Evidence) -> Finding:
    ks = e.deployments.k
    f1_fail = [k for k, t in zip(ks, e.deployments.tau_D["f1"]) if not math.isfinite(t) or t < math.pi / 4]
    f1_first = min(f1_fail) if f1_fail else math.nan
    f1_w = np.abs(e.deployments.w_lock["f1"])
    grows = [k for k in ks if k < f1_first]

    def cause():
        if not f1_fail:
            return Cause(Fault.MEMO, f"f1 (terms as derived) neither blows up nor drops on the grid up to "
                         f"k = {ks[-1]:g}")
        last_ok = max(grows) if grows else math.nan
        if grows and last_ok > 0.04:
            return Cause(Fault.MEMO, f"f1 (terms as derived) is still bounded at k = {last_ok:.3g} (|w/L| = "
                         f"{fmt(float(f1_w[list(ks).index(last_ok)]))}), a factor {last_ok / 0.02:.3g} above the "
                         f"memo's 0.02; it blows up or drops from k = {f1_first:.3g}")
        if f1_first < 0.01:
            return Cause(Fault.MEMO, f"f1 blows up or drops already at k = {f1_first:.3g}, below the memo's 0.02/2")
        return Cause(Fault.MODEL, f"the k grid brackets f1's threshold only between {fmt(last_ok)} and "
                     f"{f1_first:.3g} (grid step x{ks[1] / ks[0]:.3g})")

    return Finding({"first k of the grid where f1 blows up or drops": f1_first,
                    "largest |w/L| before it": float(np.nanmax(f1_w)) if grows else math.nan},
                   agree(0.01 <= f1_first <= 0.04, 0.005 <= f1_first <= 0.1), cause)


@claim("C8", "f2: tau_D peaks at a large value after k = 1, then levels off higher than the rigid value",
       "peak, then a level above pi/2", "peak > 2 tau_Dr and tau_Dr < last value < peak")
def f2_tau_D_peak(e: Evidence) -> Finding:
    ks, td = e.deployments.k, e.deployments.tau_D["f2"]
    over = ks > 1
    f2_peak = float(np.nanmax(td[over])) if over.any() else math.nan
    return Finding({"f2 peak tau_D (k > 1)": f2_peak, f"f2 tau_D at k = {ks[-1]:g}": td[-1]},
                   agree(f2_peak > 2 * math.pi / 2 and math.pi / 2 < td[-1] < f2_peak),
                   lambda: Cause(Fault.MEMO, f"f2 (terms as derived) peaks at tau_D = {fmt(f2_peak)} for "
                                 f"k > 1 and ends at {fmt(td[-1])} (k = {ks[-1]:g}); pi/2 = 1.571"),
                   fragile_text(e.deployments.fragile, ["f2"], lambda k: k > 1))


@claim("C9", "f2: the tip deflection grows without bounds beyond k = 1", "unbounded",
       "|w/L| still growing: value at the largest k > 2 x value at k = 100")
def f2_w_unbounded(e: Evidence) -> Finding:
    big = e.limits.large_k
    f2_10, f2_100, f2_big = (abs(e.limits("f2", k).w_lock) for k in (10.0, 100.0, None))
    return Finding({"f2 |w/L| at k = 10": f2_10, "k = 100": f2_100, f"k = {big:g}": f2_big},
                   agree(f2_big > 2 * f2_100),
                   lambda: Cause(Fault.MEMO, f"f2 (terms as derived) levels off: |w/L| = {fmt(f2_10)}, "
                                 f"{fmt(f2_100)}, {fmt(f2_big)} at k = 10, 100, {big:g} "
                                 f"({100 * (f2_big / f2_100 - 1):+.1f} % over the last two decades); it "
                                 "grows over the k <= 100 of fig 6b, which the memo read as unbounded"))


@claim("C10", "f3: for k above 1, tau_D increases somewhat above the rigid value", "above pi/2",
       "every f3 tau_D on the grid for 1 < k <= 100 above pi/2")
def f3_tau_D_above_rigid(e: Evidence) -> Finding:
    ks = e.deployments.k
    f3_over = e.deployments.tau_D["f3"][(ks > 1) & (ks <= 100)]
    return Finding({"f3 min tau_D (1 < k <= 100)": float(np.nanmin(f3_over)), "max": float(np.nanmax(f3_over))},
                   agree(bool(np.all(f3_over > math.pi / 2))),
                   lambda: Cause(Fault.MEMO, f"f3 (terms as derived) reaches tau_D = "
                                 f"{fmt(float(np.nanmin(f3_over)))} < pi/2 for 1 < k <= 100"),
                   fragile_text(e.deployments.fragile, ["f3"], lambda k: 1 < k <= 100))
