"""What the command line prints: a result's table, a scenario's summary, one-line warnings."""
from __future__ import annotations

import sys


def format_table(summary: dict) -> str:
    """A readable two-column table of a result summary."""
    rows = [("model", summary["model"]), ("status", summary["status"]), ("reason", summary["reason"])]
    rows += [(k, v) for k, v in summary["case"].items()]
    errors = summary.get("errors") or {}
    for key in ("tau_D", "w_lock", "theta_dot_lock", "v_lock", "M_R_peak"):
        if key in summary:
            v, e = summary[key], errors.get(key)
            rows.append((key, "-" if v is None else f"{v:.10g}" + ("" if e is None else f" +- {e:.2g}")))
    rows += [("warning", w["message"]) for w in summary.get("warnings", [])]
    if "engine" in summary:
        rows.append(("engine version", summary["engine"]["version"]))
    rows.append(("boomdeploy", summary["provenance"]["boomdeploy"]))
    width = max(len(str(k)) for k, _ in rows)
    return "\n".join(f"{str(k):<{width}}  {v}" for k, v in rows)


def one_line_warning(message, category, filename, lineno, file=None, line=None):
    print(f"boomdeploy: warning: {message}", file=sys.stderr)


def scenario_table(summary: dict, name: str) -> str:
    """A scenario result's summary: its status, lock-ups, warnings and each output's extremes."""
    lines = [f"{name}: {summary['status']} ({summary['reason']})"]
    lines += [f"  boom {x['boom']} locked at t = {x['t']:.10g}, theta' = {x['theta_dot']:.6g}, w = {x['w']:.6g}"
              for x in summary["lockups"]]
    lines += [f"  warning ({w['kind']}): {w['message']}" for w in summary["warnings"]]
    lines.append(f"  {'output':<18}{'min':>14}{'t_min':>11}{'max':>14}{'t_max':>11}{'final':>14}")
    lines += [f"  {key:<18}{o['min']:>14.6g}{o['t_min']:>11.5g}{o['max']:>14.6g}{o['t_max']:>11.5g}{o['final']:>14.6g}"
              for key, o in summary["outputs"].items() if o is not None]
    return "\n".join(lines)
