"""Files that carry what made them: CSV and Markdown tables with provenance, written atomically
(boomdeploy.atomic); paths checked writable before the work that fills them."""
from __future__ import annotations

import csv
import io
import json
import math
import tempfile
from pathlib import Path

from ..atomic import atomic_write
from ..case import ParameterError
from ..provenance import stamp
from ..scenario.results import ScenarioFiles, scenario_record, write_scenario  # noqa: F401  deprecated alias, issue 23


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
