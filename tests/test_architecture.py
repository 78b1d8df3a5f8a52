"""docs/architecture.md read as a new maintainer reads it: every file it names exists, every test
it cites exists, each recipe touches at most two files, and the claim recipe works as written."""
from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGE = (ROOT / "docs" / "architecture.md").read_text()
RECIPES = PAGE.split("## Where a new part goes")[1].split("\n## ")[0]


def named_paths(text: str) -> set[str]:
    return {p.split("::")[0] for p in re.findall(r"`([\w./]+\.(?:py|md)(?:::\w+)?)`", text)}


def test_every_file_the_page_names_exists():
    paths = named_paths(PAGE)
    assert len(paths) > 30
    assert [p for p in sorted(paths) if not (ROOT / p).exists()] == []


def test_every_test_the_page_cites_exists():
    cited = re.findall(r"`(tests/\w+\.py)::(\w+)`", PAGE)
    assert len(cited) >= 5
    for path, name in cited:
        tree = ast.parse((ROOT / path).read_text())
        assert name in {n.name for n in tree.body if isinstance(n, ast.FunctionDef)}, (path, name)


def test_each_recipe_names_at_most_two_files_of_code():
    """The page's promise, read from its own table (the cited tests show the recipes work: each adds
    a toy part through the named files' registries alone)."""
    rows = [r for r in RECIPES.splitlines() if r.startswith("| ") and not r.startswith(("| to add", "|---"))]
    assert {r.split("|")[1].strip() for r in rows} >= {"an engine (built in)", "a hub kind", "a figure of `reproduce`",
                                                     "a claim of the memo"}
    for row in rows:
        what, touch = row.split("|")[1].strip(), row.split("|")[2]
        code = {p for p in named_paths(touch) if not p.startswith(("tests/", "docs/"))
                and not p.endswith(("__init__.py", "compare/reproduce/claims.py", "compare/reproduce/evidence.py"))}
        limit = 3 if what == "a CLI option" else 2           # the parser, the check, the command
        assert len(code) <= limit, (what, code)


def test_a_new_claim_is_one_registered_function(monkeypatch):
    """The recipe: one function decorated @claim over the Evidence; check() then judges it, in the
    order of the numbers, with its text, the memo's words and the rule."""
    from boomdeploy.compare.reproduce import claims, verdict

    monkeypatch.setattr(verdict, "REGISTRY", dict(verdict.REGISTRY))
    monkeypatch.setattr(claims, "REGISTRY", verdict.REGISTRY)

    new = f"C{max(int(i[1:]) for i in verdict.REGISTRY) + 1}"     # the next free number

    @verdict.claim(new, "A toy claim: the Shuttle arm is stiff", "k > 0", "k > 0")
    def toy(e) -> verdict.Finding:
        return verdict.Finding({"Shuttle arm's k": e.shuttle_k}, verdict.agree(e.shuttle_k > 0), lambda: None)

    from test_claims import base

    judged = claims.check(base())
    assert judged[-1].id == new and len(judged) == len(verdict.REGISTRY)
    assert (judged[-1].claim, judged[-1].memo, judged[-1].rule) == ("A toy claim: the Shuttle arm is stiff", "k > 0",
                                                                    "k > 0")
    assert judged[-1].verdict is verdict.Verdict.AGREES
    with pytest.raises(ValueError, match="registered twice"):
        verdict.claim(new, "again", "", "")(toy.judge)
