"""Session-wide products that more than one test module reads: the executed notebooks (the
notebook tests check them, the site shows them) and one `reproduce --quick` run (its tests check
it, the site's gallery shows it).  Each is made once per session."""
from __future__ import annotations

import importlib.util
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def load_build_site():
    """docs/build_site.py, the site's build script, as a module (the tests use its functions)."""
    name = "build_site"
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, ROOT / "docs" / "build_site.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module            # before exec: its dataclasses look their module up
        spec.loader.exec_module(module)
    return sys.modules[name]


@dataclass
class Executed:
    """One notebook after execution: the notebook (with outputs), the error if a cell failed,
    the seconds it took and the files it left in its working directory."""

    notebook: object
    error: str | None
    seconds: float
    stray_files: list


@pytest.fixture(scope="session")
def executed_notebooks(tmp_path_factory) -> dict[str, Executed]:
    """{file name: Executed} of every notebook script, each run from top to bottom in a new
    kernel with an empty working directory."""
    import jupytext
    import nbclient

    build_site = load_build_site()
    out = {}
    for path in build_site.NOTEBOOKS:
        cwd = tmp_path_factory.mktemp(path.stem)
        nb = jupytext.read(path)
        start = time.perf_counter()
        try:
            build_site.execute(nb, cwd)
            error = None
        except nbclient.exceptions.CellExecutionError as err:
            error = str(err)
        out[path.name] = Executed(nb, error, time.perf_counter() - start, sorted(cwd.iterdir()))
    return out


@pytest.fixture(scope="session")
def reproduce_quick(tmp_path_factory) -> Path:
    """The output folder of one `boomdeploy reproduce --quick` run."""
    from boomdeploy.cli import main

    d = tmp_path_factory.mktemp("reproduce")
    assert main(["reproduce", "--quick", "--out", str(d), "-q", "--workers", "2"]) == 0
    return d
