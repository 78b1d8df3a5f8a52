"""A scenario's result files: the histories (CSV), the summary (JSON) and the boom shapes (CSV) of a
ScenarioResult, each with the scenario's parameters and the versions that made them, so a lost or
edited scenario file does not lose what ran."""
from __future__ import annotations

import csv
import io
import json
from dataclasses import dataclass
from pathlib import Path

from ..atomic import atomic_write
from ..provenance import stamp
from .files import to_dict


def scenario_record(result, nondimensional: bool = False) -> dict:
    """What ``boomdeploy simulate --json`` prints: a scenario's summary (ScenarioResult.summary)
    with what made it, the scenario itself as its TOML table (``parameters``; a Python function
    law by its name, scenario.to_dict) and the provenance stamp."""
    return {**result.summary(nondimensional), "parameters": to_dict(result.scenario, name_functions=True),
            "provenance": stamp()}


@dataclass(frozen=True)
class ScenarioFiles:
    """What ``write_scenario`` wrote: the histories, the summary and the shapes (None: none)."""

    csv: Path
    json: Path
    shapes: Path | None


def write_scenario(result, base, *, nondimensional: bool = False, every: float | None = None,
                   label: str | None = None) -> ScenarioFiles:
    """A scenario's run as BASE.csv (its histories after two comment lines: the provenance stamp,
    with the units, and the scenario's parameters), BASE.json (``scenario_record``) and, where the
    result has boom shapes (simulate_scenario's shapes_at), BASE_shapes.csv (t, boom, node, x, y;
    the same two comment lines; one left by an earlier run is removed where this one has none).
    every: one CSV row per interval (in the t column's unit, ScenarioResult.sampled), the summary
    still from every step; label: what made the file, on the provenance line (default
    "write_scenario NAME"; the CLI's "simulate FILE.toml")."""
    base = Path(base)
    record = scenario_record(result, nondimensional)
    units = ", outputs nondimensional (over the scenario's scales)" if nondimensional else ""
    head = (f"# boomdeploy {label or 'write_scenario ' + base.name}{units}: {json.dumps(record['provenance'])}\n"
            f"# parameters: {json.dumps(record['parameters'])}\n")
    sampled = result if every is None else result.sampled(every * (result.scenario.scales.time if nondimensional
                                                                   else 1.0))
    cols = sampled.columns(nondimensional)
    tables = [(".csv", list(cols), zip(*(c.tolist() for c in cols.values())))]
    if result.shapes:
        T, L = (result.scenario.scales.time, result.scenario.scales.length) if nondimensional else (1.0, 1.0)
        tables.append(("_shapes.csv", ["t", "boom", "node", "x", "y"],
                       [(s.t / T, s.boom, i, x / L, y / L) for s in result.shapes
                        for i, (x, y) in enumerate(zip(s.x.tolist(), s.y.tolist()))]))
    paths = {}
    for suffix, header, rows in tables:
        text = io.StringIO()
        text.write(head)
        w = csv.writer(text, lineterminator="\n")   # the comment lines' ending (csv's default is CRLF)
        w.writerow(header)
        w.writerows(rows)
        paths[suffix] = base.with_name(base.name + suffix)
        atomic_write(paths[suffix], text.getvalue())
    if not result.shapes:
        base.with_name(base.name + "_shapes.csv").unlink(missing_ok=True)
    out = ScenarioFiles(csv=paths[".csv"], json=base.with_name(base.name + ".json"), shapes=paths.get("_shapes.csv"))
    atomic_write(out.json, json.dumps(record, indent=2) + "\n")
    return out
