"""The warm path of ``reproduce``: what a finished run wrote, and what made it.

A run that finishes writes ``cache/manifest.json`` in its output folder: the plan's name (or its
grids, for a custom plan), the provenance stamp (boomdeploy's version, the hash of its source,
the libraries' versions), the hash of the reference table it plots (the one input that is not
source), and the sha256 of every file it wrote.  A rerun whose plan, stamp and reference table
are the same, and whose files are all there unchanged, would write the same files again from its
cache; ``fresh`` tells so from hashes alone, before numpy, numba, exudyn or matplotlib are
imported, so the warm run takes a fraction of a second instead of seconds.  Any difference (an
edited source file, another library version, a deleted or edited output) makes ``fresh`` None and
the run goes through its cache as before.
"""
from __future__ import annotations

import hashlib
import json
from pathlib import Path

from ..provenance import stamp
from .files import atomic_write

NAME = Path("cache") / "manifest.json"
REFERENCE = Path(__file__).with_name("reference.json")     # compare/reference.py's DATA


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _made_by(plan) -> dict:
    return {"plan": plan, "stamp": stamp(), "reference": _sha(REFERENCE)}


def fresh(out: str | Path, plan) -> Path | None:
    """The index page of ``out`` when the manifest there was written by a run of ``plan`` (a name,
    or a custom plan's grids as JSON-able data) with this source and these libraries, and every file
    it lists is there with the same hash; else None."""
    out = Path(out)
    try:
        doc = json.loads((out / NAME).read_text())
        if doc["made_by"] != json.loads(json.dumps(_made_by(plan))):
            return None
        if not all(_sha(out / name) == sha for name, sha in doc["files"].items()):
            return None
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None
    return out / "index.md" if "index.md" in doc["files"] else None


def write(out: str | Path, plan, names) -> None:
    """Record the files ``names`` (relative to ``out``) as written by a finished run of ``plan``."""
    out = Path(out)
    doc = {"made_by": _made_by(plan), "files": {n: _sha(out / n) for n in sorted(names)}}
    atomic_write(out / NAME, json.dumps(doc, indent=1, sort_keys=True) + "\n")
