"""The certification report: DIR/report.md, DIR/report.html, DIR/errors.csv (with provenance) and,
when asked, the history plots beside the reference (compare/certify_plots.py, matplotlib).

Both documents are rendered from one list of blocks, so they say the same."""
from __future__ import annotations

import html
import json
import math
from pathlib import Path

from ..provenance import stamp
from .certify import FRAGILE_FACTOR, TOLERANCES, Certificate
from .files import atomic_write, write_table

QUANT_LABEL = {"tau_D": "tau_D", "w_lock": "w_lock (w/L)", "theta_dot_lock": "theta'_lock", "v_lock": "v_lock (v/L)",
               "M_R_peak": "M_R peak (/(EI/L))"}


def _num(x, fmt=".6g") -> str:
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else format(x, fmt)


def blocks(cert: Certificate, figures: dict[str, str]) -> list[tuple]:
    """The report as ("h", level, text) | ("p", text) | ("table", header, rows) | ("img", path, alt)."""
    e = cert.engine
    verdict = cert.outcome.value
    out: list[tuple] = [("h", 1, f"Certification of engine {e['name']}: {verdict}"),
                        ("p", f"Engine: {e['name']}, version {e['version']}. Cache key: {e['key']} (each case ran "
                              "with the reference's post-lock window, whatever the key says of post_lock_periods)."),
                        ("p", f"{cert.tally()} (reference table: {cert.reference}); wall time {cert.seconds:.1f} s, "
                              f"{sum(c.seconds for c in cert.cases) / max(1, len(cert.cases)):.2f} s per case."),
                        ("p", "Rule: |engine - reference| <= reference error bar + abs + rel |reference| per "
                              "quantity (the bar: 3 |L3 - L2| of the reference's ladder of three discretisations "
                              "where they converge at an order of at least 1/2, else 3 times their range; " + "; ".join(f"{q}: abs {t.abs:g}, rel {t.rel:g}"
                                                       for q, t in TOLERANCES.items())
                              + f"). Fragile cases (a near first passage of pi/2 in the reference) are marked * and "
                              f"allowed {FRAGILE_FACTOR:g} times as much; a fragile case also passes by crossing at "
                              "one of the reference's near misses (theta within 0.01 rad of pi/2 before its "
                              "crossing: a model that differs by more than that gap may cross there), judged with "
                              "the plain allowance: tau_D against the near miss's tau, w_lock and v_lock against the "
                              "reference's histories there. A quantity the reference does not give is not judged, "
                              "nor one it cannot give converged: without damping, theta_dot_lock, whose modal series "
                              "has no limit (its two-grid bars failed to cover its error in 9 of 38 cases of "
                              "bench/convergence_models.py), and M_R_peak, the post-lock peak that inherits it. A case passes when its status is the reference's and "
                              "every judged quantity is inside.")]
    out.append(("h", 2, "Verdict per case"))
    out.append(("table", ["case", "k", "m_T", "m_R", "zeta", "status", "verdict", "seconds", "what is wrong"],
                [[c.name + (" *" if c.fragile else ""), _num(c.case.k, "g"), _num(c.case.m_T, "g"),
                  str(c.case.as_dict()["m_R"]), _num(c.case.zeta, "g"), c.status.value,
                  "pass" if c.passed else "FAIL", _num(c.seconds, ".2f"), "; ".join(c.problems) or "-"]
                 for c in cert.cases]))
    out.append(("h", 2, "Errors against the reference and its error bars"))
    out.append(("p", "Per quantity: engine - reference (error bar of the reference; allowance), and the share "
                     "of the allowance it uses."))
    qs = [q for q in TOLERANCES if any(ch.quantity == q for c in cert.cases for ch in c.checks)]
    rows = []
    for c in cert.cases:
        by = {ch.quantity: ch for ch in c.checks}
        cells = [c.name + (" *" if c.fragile else "")]
        for q in qs:
            ch = by.get(q)
            used = f" {100 * abs(ch.error) / ch.allowed:.3g} %" if ch is not None and ch.passed is not None \
                and ch.allowed > 0 and math.isfinite(ch.error) else ""
            cells.append("-" if ch is None else f"{_num(ch.error, '+.2e')} ({_num(ch.bar, '.1e')}; "
                         f"{_num(ch.allowed, '.1e')}){used}" + {True: "", False: " FAIL", None: " not judged"}[ch.passed])
        h = c.histories
        cells.append("-" if h is None else _num(h.theta_max_abs, ".2e"))
        rows.append(cells)
    out.append(("table", ["case"] + [QUANT_LABEL[q] for q in qs] + ["max |theta - theta_ref|"], rows))
    fragile = [c for c in cert.cases if c.fragile]
    if fragile:
        out.append(("h", 2, "Fragile cases: where the first passage was judged"))
        out.append(("table", ["case", "verdict", "passage judged"],
                    [[c.name, "pass" if c.passed else "FAIL", c.passage or "-"] for c in fragile]))
    unjudged = sorted({ch.note for c in cert.cases for ch in c.checks if ch.passed is None})
    if unjudged:
        out.append(("h", 2, "Not judged"))
        for note in unjudged:
            who = [f"{ch.quantity} of {c.name}" for c in cert.cases for ch in c.checks if ch.note == note]
            out.append(("p", f"{', '.join(who)}: {note}."))
    out.append(("h", 2, "Convergence in the engine's own discretisation"))
    if cert.convergence:
        out.append(("p", f"The cheapest non-fragile cases again on the refined engine {cert.convergence[0].refined}: "
                         "the change of each scalar estimates the engine's own discretisation error at its "
                         "setting."))
        qs2 = list(cert.convergence[0].changes)
        out.append(("table", ["case"] + [f"|d {q}|" for q in qs2] + ["refined status", "refined seconds"],
                    [[v.name] + [_num(v.changes[q], ".2e") for q in qs2] + [v.status.value, _num(v.seconds, ".1f")]
                     for v in cert.convergence]))
    elif cert.convergence_error:
        out.append(("p", f"Not run: {cert.convergence_error}."))
    else:
        out.append(("p", "Not run: the engine has no refined() discretisation, or convergence was switched off."))
    if figures:
        out.append(("h", 2, "Histories beside the reference"))
        for name, path in figures.items():
            out.append(("img", path, f"theta, v and w of {name}: engine and reference"))
    out.append(("h", 2, "Provenance"))
    out.append(("p", "boomdeploy and libraries: " + json.dumps(stamp(), sort_keys=True)))
    return out


def _cell(x) -> str:
    return str(x).replace("|", "\\|")


def markdown(bl: list[tuple]) -> str:
    lines: list[str] = []
    for b in bl:
        if b[0] == "h":
            lines += ["#" * b[1] + " " + b[2], ""]
        elif b[0] == "p":
            lines += [b[1], ""]
        elif b[0] == "table":   # a | inside a cell ends it: escaped, as GitHub's and Python-Markdown's tables read it
            lines += ["| " + " | ".join(_cell(x) for x in b[1]) + " |", "|" + "---|" * len(b[1])]
            lines += ["| " + " | ".join(_cell(x) for x in r) + " |" for r in b[2]] + [""]
        elif b[0] == "img":
            lines += [f"![{b[2]}]({b[1]})", ""]
    return "\n".join(lines)


def to_html(bl: list[tuple], title: str) -> str:
    e = html.escape
    body: list[str] = []
    for b in bl:
        if b[0] == "h":
            body.append(f"<h{b[1]}>{e(b[2])}</h{b[1]}>")
        elif b[0] == "p":
            body.append(f"<p>{e(b[1])}</p>")
        elif b[0] == "table":
            head = "".join(f"<th>{e(h)}</th>" for h in b[1])
            rows = "".join("<tr>" + "".join(f"<td class='{'fail' if 'FAIL' in str(x) else ''}'>{e(str(x))}</td>"
                                            for x in r) + "</tr>" for r in b[2])
            body.append(f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>")
        elif b[0] == "img":
            body.append(f"<figure><img src='{e(b[1])}' alt='{e(b[2])}' width='720'><figcaption>{e(b[2])}"
                        "</figcaption></figure>")
    style = ("body{font-family:sans-serif;max-width:70em;margin:2em auto}table{border-collapse:collapse;"
             "font-size:90%}td,th{border:1px solid #ccc;padding:2px 6px}td.fail{color:#b00;font-weight:bold}")
    return (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{e(title)}</title><style>{style}</style>"
            f"</head><body>{''.join(body)}</body></html>\n")


def write_report(cert: Certificate, out: str | Path, *, plots: bool = False) -> Path:
    """DIR/report.md, report.html, errors.csv (and figures/ when ``plots``); returns report.md."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    figures: dict[str, str] = {}
    if plots:
        from .certify_plots import history_figure, save

        (out / "figures").mkdir(exist_ok=True)
        for ref, result in zip(cert.references, cert.results):
            name = f"figures/{_slug(ref.name)}.png"
            save(history_figure(ref, result), out / name)
            figures[ref.name] = name
    bl = blocks(cert, figures)
    atomic_write(out / "report.md", markdown(bl))
    atomic_write(out / "report.html", to_html(bl, bl[0][2]))
    write_table(out / "errors.csv", cert.cases, {
        "engine": cert.engine, "passed": cert.passed, "outcome": cert.outcome.value, "complete": cert.complete,
        "post_lock_periods": "each case ran with the reference's window (its row), whatever the engine key says"})
    return out / "report.md"


def _slug(name: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "-_." else "_" for ch in name)
