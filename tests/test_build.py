"""The build: the package metadata that setuptools writes from pyproject.toml, with no deprecation.

setuptools stops building a ``license = { text = ... }`` table after 2027-02-18; the README's two
commands would then fail on a fresh machine.  This builds the metadata as pip does (PEP 517's
``prepare_metadata_for_build_wheel``) in a copy of the project, with every warning shown.
"""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SOURCES = ("pyproject.toml", "README.md", "LICENSE", "boomdeploy", "reduced", "models", "compare")


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    pytest.importorskip("setuptools", minversion="77")
    tree = tmp_path_factory.mktemp("tree")
    for name in SOURCES:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, tree / name, ignore=shutil.ignore_patterns("__pycache__"))
        else:
            shutil.copy2(src, tree / name)
    out = tmp_path_factory.mktemp("metadata")
    code = ("import sys; from setuptools import build_meta as b; "
            "print(b.prepare_metadata_for_build_wheel(sys.argv[1]))")
    proc = subprocess.run([sys.executable, "-W", "always", "-c", code, str(out)], cwd=tree,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    dist_info = out / proc.stdout.strip().splitlines()[-1]
    return dist_info, proc.stdout + proc.stderr


def test_license_is_an_spdx_expression_with_its_file(built):
    dist_info, _ = built
    metadata = (dist_info / "METADATA").read_text()
    fields = [line.split(": ", 1) for line in metadata.split("\n\n", 1)[0].splitlines() if ": " in line]
    assert ["License-Expression", "MIT"] in fields
    assert ["License-File", "LICENSE"] in fields
    assert not any(name == "License" for name, _ in fields)      # the deprecated free-text field
    assert (dist_info / "licenses" / "LICENSE").read_text().startswith("MIT License")


def test_the_build_warns_of_nothing(built):
    _, log = built
    assert "deprecat" not in log.lower(), log


def test_every_subpackage_is_listed_so_that_a_wheel_carries_it():
    """setuptools takes the packages pyproject.toml lists (the folders are mapped by hand, so no
    discovery): a folder with an __init__.py left out of the list would work in the editable
    install and be missing from a wheel."""
    import tomllib

    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    folders = {"boomdeploy": ROOT / "boomdeploy", "boomdeploy.reduced": ROOT / "reduced",
               "boomdeploy.models": ROOT / "models", "boomdeploy.compare": ROOT / "compare"}
    assert {k: ROOT / v for k, v in config["package-dir"].items()} == folders
    found = {".".join((top,) + init.parent.relative_to(folder).parts)
             for top, folder in folders.items() for init in folder.rglob("__init__.py")}
    assert sorted(config["packages"]) == sorted(found)
