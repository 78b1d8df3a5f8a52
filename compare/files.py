"""Files that carry what made them: atomic writes, CSV and Markdown tables with provenance; paths
checked writable before the work that fills them."""
from __future__ import annotations

import csv
import io
import json
import math
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

from ..case import ParameterError
from ..provenance import stamp


def atomic_write(path: Path, text: str | bytes) -> None:
    """Write text (or bytes) so that the file is either the old one or the whole new one, never half.
    An OSError names ``path``, not the temporary file beside it."""
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as err:
        raise OSError(err.errno, f"cannot write {path}: {err.strerror}") from None
    try:
        with os.fdopen(fd, "wb" if isinstance(text, bytes) else "w") as f:
            f.write(text)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)       # mkstemp makes 0600; a result file is for others too
        os.replace(tmp, path)
    except BaseException as err:
        os.unlink(tmp)
        if isinstance(err, OSError):
            raise OSError(err.errno, f"cannot write {path}: {err.strerror}") from None
        raise


def check_folder(name: str, folder) -> Path:
    """A folder that exists or can be made, and takes a file: refused now, not after the work."""
    if not str(folder).strip():          # Path("") is the working folder: a slip, not a choice
        raise ParameterError(f"{name} is empty: give a folder")
    path = Path(folder)
    if path.exists() and not path.is_dir():
        raise ParameterError(f"{name} {str(path)!r} is an existing file, not a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as err:
        raise ParameterError(f"{name} {str(path)!r} is not a writable folder: {err.strerror}") from None
    return path


def check_file(name: str, path) -> Path:
    """A file that atomic_write can make: its folder made and checked now, before the work."""
    path = Path(path)
    if path.is_dir():
        raise ParameterError(f"{name} {str(path)!r} is a folder, not a file")
    check_folder(f"{name}: the folder of", path.parent)
    return path


def _cell(x):
    if isinstance(x, (dict, list)):
        return json.dumps(x, sort_keys=True)
    if isinstance(x, float):
        return "" if math.isnan(x) else f"{x:.10g}"
    return "" if x is None else str(x)


def _dicts(rows) -> list[dict]:
    """Plain rows, or typed records (PairErrors, certification rows) by their ``as_dict()``."""
    return [r.as_dict() if hasattr(r, "as_dict") else r for r in rows]


def columns(rows: list[dict]) -> list[str]:
    """The union of the rows' keys in first-seen order; provenance goes in the header instead."""
    cols: list[str] = []
    for r in rows:
        cols += [c for c in r if c not in cols and c != "provenance"]
    return cols


def csv_text(rows: list[dict], meta: dict) -> str:
    """CSV with the provenance and the caller's metadata as '# ' lines first (pandas: comment='#')."""
    rows = _dicts(rows)
    out = io.StringIO()
    for key, value in {**meta, "provenance": stamp()}.items():
        out.write(f"# {key}: {json.dumps(value, sort_keys=True)}\n")
    cols = columns(rows)
    w = csv.writer(out, lineterminator="\n")
    w.writerow(cols)
    for r in rows:
        w.writerow([_cell(r.get(c)) for c in cols])
    return out.getvalue()


def markdown_table(rows: list[dict]) -> str:
    """The rows as a Markdown table alone (an empty cell is '-')."""
    rows = _dicts(rows)
    cols = columns(rows)
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(_cell(r.get(c)) or "-" for c in cols) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def markdown_text(rows: list[dict], meta: dict, title: str) -> str:
    """A Markdown file: the title, the provenance and the caller's metadata as a list, the table."""
    lines = [f"# {title}", ""]
    lines += [f"- {key}: `{json.dumps(value, sort_keys=True)}`" for key, value in {**meta, "provenance": stamp()}.items()]
    return "\n".join(lines) + "\n\n" + markdown_table(rows)


def table_record(rows: list[dict], meta: dict) -> dict:
    """A table as one object for JSON (``json.dumps(..., allow_nan=False)`` takes it): the caller's
    metadata, the rows and the provenance; nan is null (absent, as the tables' empty cells),
    +-inf is "inf"/"-inf" (as Case.as_dict writes m_R)."""
    return _finite({**meta, "rows": _dicts(rows), "provenance": stamp()})


def _finite(x):
    if isinstance(x, dict):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None if math.isnan(x) else ("inf" if x > 0 else "-inf")
    return x


def write_table(path: Path, rows: list[dict], meta: dict, title: str = "boomdeploy table") -> Path:
    """A table as .csv or .md by the suffix of path."""
    path = Path(path)
    if path.suffix == ".md":
        atomic_write(path, markdown_text(rows, meta, title))
    elif path.suffix == ".csv":
        atomic_write(path, csv_text(rows, meta))
    else:
        raise ValueError(f"table files end in .csv or .md, got {path.name}")
    return path


def scenario_record(result, nondimensional: bool = False) -> dict:
    """What ``boomdeploy simulate --json`` prints: a scenario's summary (ScenarioResult.summary)
    with what made it, the scenario itself as its TOML table (``parameters``; a Python function
    law by its name, scenario.to_dict) and the provenance stamp."""
    from ..scenario import to_dict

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
