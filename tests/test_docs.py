"""Every code block of README.md and docs/*.md runs (sybil), or says why it does not.

- ```python blocks run in order, one namespace per file (a later block uses what an earlier one
  defined), in an empty temporary working directory per file;
- ```bash blocks run as bash scripts (set -e) there, with this venv's commands first on PATH;
- ```text blocks are not code (formulas, printed output) and are not run;
- a block preceded by `<!-- skip: next "reason" -->` is skipped with that reason (shown by
  pytest -rs), and the reason must be given.

No other kind of block is allowed, and no indented code block: each block says what it is.
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from sybil import Sybil
from sybil.parsers.markdown import CodeBlockParser, PythonCodeBlockParser, SkipParser

from conftest import ROOT

FILES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
LANGUAGES = ("python", "bash", "text")
FENCE = re.compile(r"^```(\S*)", re.M)
SKIP = re.compile(r"<!-- skip: next (.*?) -->")


def run_bash(example) -> None:
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    p = subprocess.run(["bash", "-e", "-c", example.parsed], capture_output=True, text=True, env=env,
                       timeout=600)
    if p.returncode:
        raise AssertionError(f"exit status {p.returncode}:\n{example.parsed}\n--- stderr:\n{p.stderr[-3000:]}")


SYBIL = Sybil(parsers=[PythonCodeBlockParser(), CodeBlockParser("bash", run_bash), SkipParser()])


def _items():
    """(file, [examples]) per code block: each block with the skip directives just before it."""
    out = []
    for path in FILES:
        document = SYBIL.parse(path)
        pending = []
        for example in document:
            pending.append(example)
            if not isinstance(example.parsed, tuple):           # a code block (a directive is a tuple)
                out.append(pytest.param(path, pending, id=f"{path.relative_to(ROOT)}:{example.line}"))
                pending = []
    return out


@pytest.fixture(scope="module")
def workdirs(tmp_path_factory):
    return {path: tmp_path_factory.mktemp(path.stem) for path in FILES}


@pytest.mark.parametrize("path,examples", _items())
@pytest.mark.slow
def test_code_block_runs(path, examples, workdirs, monkeypatch):
    monkeypatch.chdir(workdirs[path])
    for example in examples:
        example.evaluate()


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_block_is_fenced_with_a_kind_and_every_skip_has_a_reason(path):
    import markdown

    text = path.read_text()
    fences = FENCE.findall(text)[::2]                 # opening fences (every other one closes)
    assert all(lang in LANGUAGES for lang in fences), f"code blocks must be one of {LANGUAGES}: {fences}"
    html = markdown.markdown(text, extensions=["fenced_code", "tables", "admonition"])
    assert html.count("<pre>") == len(fences), "an indented code block: fence it as python, bash or text"
    for reason in SKIP.findall(text):
        assert re.fullmatch(r'"[^"]{20,}"', reason), f"a skip needs a reason in quotes: {reason!r}"
