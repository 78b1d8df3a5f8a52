"""The memo's claims C1..C18 (compare/reproduce/claims*.py): one registered check each, every verdict
and cause pinned on a small synthetic evidence record per branch, and the QUICK plan's verdicts
pinned against the table of docs/reproduce.md."""
import csv
import math
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from boomdeploy.compare.reproduce.claims import REGISTRY, Fault, Verdict, check
from boomdeploy.compare.reproduce.evidence import (Band, Damping, Deployments, Evidence, LevelPoint, Limits, Moments,
                                                   RigidTimes, Thresholds)

ROOT = Path(__file__).resolve().parents[1]
INF = math.inf
HALF_PI = math.pi / 2
K = np.array([0.005, 0.01, 0.02, 0.05, 0.1, 0.3, 0.5, 2.0, 10.0, 100.0])
AGREES, PARTLY, DISAGREES = Verdict.AGREES, Verdict.PARTLY, Verdict.DISAGREES
MEMO, MODEL = Fault.MEMO, Fault.MODEL


def const(x):
    return np.full(len(K), float(x))


def base() -> Evidence:
    """Evidence on which every claim agrees."""
    nan = math.nan
    tau_D = {"linear": const(1.58), "f4": const(1.58), "f3": np.where(K > 1, 1.7, 1.58),
             "f2": np.array([1.58] * 7 + [3.0, 4.0, 2.5]), "f1": np.array([1.58, 1.58] + [nan] * 8)}
    w_lock = {"linear": np.where(K > 1, 1.5, 0.2), "f4": np.where(K > 1, 0.95, 0.2), "f3": const(0.2),
              "f2": const(0.2), "f1": np.array([0.01, 0.02] + [nan] * 8)}
    ex_t = np.where(K > 1, 0.2, 1.58)
    ex_t[-1] = 0.2
    ex_w = np.where(K > 1, 0.9, 0.2)
    ex_w[-1] = 0.95
    deployments = Deployments(K, tau_D, w_lock, Band(K, ex_t - 1e-3, ex_t + 1e-3, ex_t),
                              Band(K, ex_w - 1e-3, ex_w + 1e-3, ex_w), {})
    km = np.array([0.01, 0.03, 0.1])
    rigid = 0.5 * np.sqrt(km)
    moments = Moments(km, 1.2 * rigid, rigid, Band(km, 1.05 * rigid, 1.15 * rigid, 1.1 * rigid))
    scan = tuple(float(x) for x in np.geomspace(0.1, 100, 7))
    maps = {(n, c): {(INF, 1.0): v} for n, c, v in (("f4", "deflection", 0.9), ("f4", "deploy_time", 1.8),
                                                     ("linear", "deflection", 0.8), ("linear", "deploy_time", 2.8),
                                                     ("ritz", "deflection", 9.0), ("exudyn", "deflection", 1.2),
                                                     ("exudyn", "deploy_time", 4.1))}
    big = 1e4
    points = {("linear", big): LevelPoint(0.19, 1.61), ("f4", big): LevelPoint(1.0, 1.26),
              ("f4-printed", big): LevelPoint(1.0, 1.1), ("f3", big): LevelPoint(1.0, 1.21),
              ("f3", 100.0): LevelPoint(1.0, 1.2), ("f2", 10.0): LevelPoint(1.0, 1.0),
              ("f2", 100.0): LevelPoint(1.0, 2.0), ("f2", big): LevelPoint(1.0, 5.0)}
    return Evidence(deployments, RigidTimes((0.01, 1.0, 100.0), {0.0: [0.5, 1.0, 1.58], 1.0: [0.4, 0.9, 1.575]}),
                    Damping({"f4": 0.5, "exudyn": 0.75}), moments, Thresholds(maps, scan, 2),
                    Limits(big, points), shuttle_k=0.1, shuttle_m_T=0.5)


# the evidence changed: one part of a record replaced


def level(name, k, **values):
    def change(e):
        pts = dict(e.limits.points)
        key = (name, e.limits.large_k if k is None else k)
        pts[key] = replace(pts[key], **values)
        return replace(e, limits=replace(e.limits, points=pts))
    return change


def curve(which, name, values, where=lambda k: np.ones_like(k, bool)):
    """deployments.<which>[name] set to ``values`` where ``where(K)``."""
    def change(e):
        d = e.deployments
        curves = dict(getattr(d, which))
        curves[name] = np.where(where(K), values, curves[name])
        return replace(e, deployments=replace(d, **{which: curves}))
    return change


def exudyn_tau_D(values, spread=1e-3, where=lambda k: k <= 0.5):
    def change(e):
        d, b = e.deployments, e.deployments.exudyn_tau_D
        f = np.where(where(K), values, b.finest)
        s = np.where(where(K), spread, b.hi - b.finest)
        return replace(e, deployments=replace(d, exudyn_tau_D=Band(K, f - s, f + s, f)))
    return change


def exudyn_w(last):
    def change(e):
        d, b = e.deployments, e.deployments.exudyn_w_lock
        f = b.finest.copy()
        f[-1] = last
        return replace(e, deployments=replace(d, exudyn_w_lock=Band(K, f - 0.05, f + 0.05, f)))
    return change


def onset(**k_star):
    def change(e):
        maps = dict(e.thresholds.maps)
        for name, v in k_star.items():
            maps[(name, "deflection")] = {(INF, 1.0): v}
        return replace(e, thresholds=replace(e.thresholds, maps=maps))
    return change


def moments(f4=None, exudyn=None, spread=None):
    def change(e):
        m = e.moments
        ex = m.exudyn if exudyn is None else Band(m.k, exudyn * m.rigid - spread, exudyn * m.rigid + spread,
                                                 exudyn * m.rigid)
        return replace(e, moments=replace(m, f4=m.f4 if f4 is None else f4 * m.rigid, exudyn=ex))
    return change


def fragile(**points):
    return lambda e: replace(e, deployments=replace(e.deployments, fragile=points))


def part(**fields):
    return lambda e: replace(e, **fields)


CASES = [  # (claim, what changed, verdict, fault, erratum, cause's words)
    ("C1", onset(exudyn=math.nan), PARTLY, MODEL, "", "no point of the scan k = 0.1..100 is past the threshold for exudyn"),
    ("C1", onset(linear=0.48), PARTLY, MODEL, "", "linear k* = 0.48: within the search's resolution"),
    ("C1", onset(f4=5.0, linear=6.0, exudyn=7.0), DISAGREES, MEMO, "", "f4 k* = 5, linear k* = 6, exudyn k* = 7: beyond"),
    ("C2", level("linear", None, tau_D=0.5), DISAGREES, MEMO, "", "the linear eqs (9)-(10) give tau_D = 0.5 at k = 10000"),
    ("C3", level("linear", None, w_lock=-1.8), DISAGREES, MEMO, "E5", "|w/L| = 1.8 at k = 10000"),
    ("C4", level("f4", None, w_lock=1.5), DISAGREES, MEMO, "E3", "|w/L| = 1.5 at k = 10000, with (A10) as printed 1.1"),
    ("C5", level("f3", None, w_lock=1.33), PARTLY, MEMO, "", "give |w/L| = 1.2 at k = 100 and 1.33 at k = 10000: +11 %"),
    ("C5", lambda e: level("f3", 100.0, w_lock=1.4)(level("f3", None, w_lock=1.4)(e)), DISAGREES, MEMO, "", "+17 %"),
    ("C6", exudyn_w(0.85), PARTLY, MODEL, "", "there |w/L| = 0.85 (discretisations 0.8..0.9), tau_D = 0.2; at k = 10"),
    ("C6", exudyn_w(0.5), DISAGREES, MODEL, "", "the largest k computed is 100: there |w/L| = 0.5"),
    ("C7", curve("tau_D", "f1", 1.58), DISAGREES, MEMO, "", "neither blows up nor drops on the grid up to k = 100"),
    ("C7", curve("tau_D", "f1", 1.58, lambda k: k < 0.1), PARTLY, MEMO, "", "still bounded at k = 0.05"),
    ("C7", curve("tau_D", "f1", math.nan), PARTLY, MEMO, "", "f1 blows up or drops already at k = 0.005"),
    ("C7", curve("tau_D", "f1", 1.58, lambda k: k < 0.05), PARTLY, MODEL, "", "only between 0.02 and 0.05 (grid step x2)"),
    ("C8", curve("tau_D", "f2", 2.0, lambda k: k > 1), DISAGREES, MEMO, "", "peaks at tau_D = 2 for k > 1 and ends at 2"),
    ("C9", level("f2", None, w_lock=2.1), DISAGREES, MEMO, "", "levels off: |w/L| = 1, 2, 2.1 at k = 10, 100, 10000 (+5.0 %"),
    ("C10", curve("tau_D", "f3", 1.5, lambda k: k == 2), DISAGREES, MEMO, "", "reaches tau_D = 1.5 < pi/2"),
    ("C11", curve("tau_D", "f4", HALF_PI * 1.07, lambda k: k == 0.3), PARTLY, MEMO, "",
     "f4's own equations depart from pi/2 by 7 % at k = 0.3: the flexural ripple"),
    ("C11", exudyn_tau_D(HALF_PI * 1.08, where=lambda k: k == 0.3), PARTLY, MEMO, "",
     "Exudyn's tau_D departs from pi/2 by 8 % at k = 0.3, its discretisations within 0.002 there"),
    ("C11", exudyn_tau_D(HALF_PI * 1.08, spread=0.1, where=lambda k: k == 0.3), PARTLY, MODEL, "",
     "but its discretisations spread by 0.2 there"),
    ("C11", curve("tau_D", "linear", HALF_PI * 1.15, lambda k: k == 0.1), DISAGREES, MEMO, "", "linear's own equations"),
    ("C12", curve("tau_D", "linear", 1.58 + 0.07, lambda k: k == 0.3), PARTLY, MEMO, "",
     "linear's tau_D differs from Exudyn's by 0.07 at k = 0.3, its discretisations within 0.002 there: the one-mode"),
    ("C12", lambda e: exudyn_tau_D(1.58, spread=0.1)(curve("tau_D", "f4", 1.58 + 0.07, lambda k: k == 0.3)(e)),
     PARTLY, MODEL, "", "f4's tau_D differs from Exudyn's by 0.07 at k = 0.3, but its discretisations spread by 0.2"),
    ("C12", curve("tau_D", "f4", 1.58 + 0.2, lambda k: k == 0.01), DISAGREES, MEMO, "", "by 0.2 at k = 0.01"),
    ("C13", curve("w_lock", "f4", 1.3, lambda k: k == 100), PARTLY, MODEL, "",
     "Exudyn's |w/L| = 0.95 is short of its limit 1; against that limit (f4 1.26, linear 1.61 at k = 10000) the "
     "errors are 0.26 and 0.61"),
    ("C13", lambda e: level("f4", None, w_lock=1.5)(curve("w_lock", "f4", 1.3, lambda k: k == 100)(e)), PARTLY, MEMO,
     "", "f4's error 0.35 against linear's 0.55 at k = 100, and 0.5 against 0.61 in the limit"),
    ("C13", curve("w_lock", "f4", 1.6, lambda k: k == 100), DISAGREES, MODEL, "", "short of its limit 1"),
    ("C13", lambda e: level("f4", None, w_lock=1.6)(curve("w_lock", "f4", 1.6, lambda k: k == 100)(e)), DISAGREES,
     MEMO, "", "f4's error 0.65 against linear's 0.55 at k = 100"),
    ("C14", part(damping=Damping({"f4": 1.2, "exudyn": 0.75})), DISAGREES, MEMO, "", "ratio is 1.2 (f4)"),
    ("C15", lambda e: replace(e, moments=replace(e.moments, rigid=e.moments.k ** 0.6)), DISAGREES, MODEL, "",
     "fitted exponent 0.6, where the law is exact"),
    ("C16", moments(f4=0.9), PARTLY, MEMO, "", "f4's own peak is below the rigid-deploy one at k = 0.01, 0.03, 0.1"),
    ("C16", moments(exudyn=0.5, spread=1e-4), PARTLY, MEMO, "",
     "Exudyn's peak is below the rigid-deploy one by more than its discretisations' spread at 3 of 3 k"),
    ("C16", moments(exudyn=0.99, spread=0.1), PARTLY, MODEL, "",
     "Exudyn's peak is below the rigid-deploy one within its discretisations' spread"),
    ("C16", moments(f4=0.9, exudyn=0.9, spread=0.1), DISAGREES, MEMO, "", "f4's own peak is below"),
    ("C17", part(shuttle_k=0.3), PARTLY, MODEL, "", "k = 0.3 from public arm data"),
    ("C17", part(shuttle_k=1.0), DISAGREES, MODEL, "", "k = 1 from public arm data"),
    ("C18", part(rigid=RigidTimes((0.01, 1.0), {1.0: [0.4, 1.3]})), DISAGREES, MODEL, "",
     "the largest m_R computed is 1: tau_Dr there 1.3 (m_T = 1)"),
]


def test_every_claim_is_registered_once_with_its_text_and_rule():
    assert sorted(REGISTRY) == sorted(f"C{i}" for i in range(1, 19))
    assert all(c.claim and c.memo and c.rule and c.id == i for i, c in REGISTRY.items())
    assert [c.id for c in check(base())] == [f"C{i}" for i in range(1, 19)]


def test_on_the_base_evidence_every_claim_agrees_without_a_cause_or_warning():
    for c in check(base()):
        assert (c.verdict, c.cause, c.warnings) == (AGREES, None, ""), c
        assert re.search(r"\d", c.ours)


def test_every_claim_has_a_case_for_each_verdict_it_can_give():
    pinned = {(cid, v) for cid, _, v, *_ in CASES}
    assert {cid for cid, _ in pinned} == set(REGISTRY)
    assert all((cid, DISAGREES) in pinned or (cid, PARTLY) in pinned for cid in REGISTRY)


@pytest.mark.parametrize("cid, change, verdict, fault, erratum, words", CASES,
                         ids=[f"{c[0]}-{c[2].value}-{i}" for i, c in enumerate(CASES)])
def test_a_claims_verdict_and_cause(cid, change, verdict, fault, erratum, words):
    c = REGISTRY[cid](change(base()))
    assert c.verdict is verdict and c.cause is not None, c
    assert (c.cause.fault, c.cause.erratum) == (fault, erratum), c.cause
    assert words in c.cause.evidence, c.cause.evidence


@pytest.mark.parametrize("cid, change, words", [
    ("C2", level("linear", None, fragile=True), "fragile first passage read: linear at k = 1e+04"),
    ("C4", level("f4", None, fragile=True), "f4 at k = 1e+04"),
    ("C6", fragile(exudyn=[10.0, 100.0]), "fragile first passage read: exudyn at k = 100"),
    ("C8", fragile(f2=[0.5, 10.0]), "f2 at k = 10"),
    ("C10", fragile(f3=[2.0]), "f3 at k = 2"),
    ("C11", fragile(f4=[0.1, 2.0], exudyn=[0.5]), "f4 at k = 0.1; exudyn at k = 0.5"),
    ("C12", fragile(linear=[2.0]), "linear at k = 2"),
    ("C13", fragile(exudyn=[10.0]), "exudyn at k = 10")])
def test_a_claim_warns_of_the_fragile_first_passages_it_reads(cid, change, words):
    c = REGISTRY[cid](change(base()))
    assert c.verdict is AGREES and c.warnings.endswith(words) and c.warnings.startswith("fragile first passage read")


# ------------------------------------------------------------------- the QUICK plan's verdicts, as documented

def documented() -> dict[str, tuple[str, str]]:
    """{claim: (verdict, fault)} of the QUICK plan's table in docs/reproduce.md."""
    text = (ROOT / "docs" / "reproduce.md").read_text()
    table = text.split("<!-- quick-verdicts -->")[1]
    return {m[1]: (m[2], m[3].strip()) for m in re.finditer(r"^\| (C\d+) \| (\w+) \| ([^|]*)\|", table, re.M)}


def test_the_documented_table_names_every_claim():
    assert list(documented()) == [c.id for c in check(base())]


@pytest.mark.slow
def test_the_quick_plans_verdicts_are_the_documented_ones(reproduce_quick):
    rows = list(csv.DictReader(line for line in (reproduce_quick / "claims.csv").open() if not line.startswith("#")))
    assert {r["id"]: (r["verdict"], r["fault"]) for r in rows} == documented()
