"""The import structure (../shared/DESIGN.md, "How the parts fit"), read from the source's AST, so
that the package-dir mapping (boomdeploy.reduced = reduced/, ...) is followed, every import counted
(at module level and inside functions, where the lazy ones are):

- reduced/ and models/ know the Case, the Scenario and the result types, and nothing of each other
  or of compare/;
- the core (boomdeploy/) imports no layer above it at module level, and never the CLI;
- nothing but the CLI and ``__main__`` imports the CLI;
- no import cycle anywhere (the lazy imports counted), and no module takes another's private
  (underscore) name.
"""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = {"boomdeploy": ROOT / "boomdeploy", "boomdeploy.reduced": ROOT / "reduced",
            "boomdeploy.models": ROOT / "models", "boomdeploy.compare": ROOT / "compare"}


def modules():
    for package, folder in PACKAGES.items():
        for path in sorted(folder.rglob("*.py")):    # subpackages too (compare/engines/, ...)
            parts = path.relative_to(folder).with_suffix("").parts
            sub = ".".join((package,) + parts[:-1])
            name = sub if parts[-1] == "__init__" else f"{sub}.{parts[-1]}"
            yield name, sub, path


def imports(name: str, package: str, path: Path):
    """(imported module, at module level?) for every import in the file."""
    tree = ast.parse(path.read_text())
    top = {id(n) for n in tree.body}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield a.name, id(node) in top
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            for a in node.names:       # "from . import scenario" imports a module
                yield (f"{mod}.{a.name}" if f"{mod}.{a.name}" in MODULES else mod), id(node) in top


MODULES = {name for name, _, _ in modules()}
GRAPH = {name: [(m, top) for m, top in imports(name, package, path) if m.startswith("boomdeploy")]
         for name, package, path in modules()}


def layer(module: str) -> str:
    for package in ("boomdeploy.reduced", "boomdeploy.models", "boomdeploy.compare"):
        if module == package or module.startswith(package + "."):
            return package
    return "boomdeploy.cli" if module.startswith("boomdeploy.cli") else "core"


@pytest.mark.parametrize("lower", ["boomdeploy.reduced", "boomdeploy.models"])
def test_reduced_and_models_know_neither_each_other_nor_compare(lower):
    other = {"boomdeploy.reduced": "boomdeploy.models", "boomdeploy.models": "boomdeploy.reduced"}[lower]
    wrong = [(m, i) for m, edges in GRAPH.items() if layer(m) == lower
             for i, _ in edges if layer(i) in (other, "boomdeploy.compare", "boomdeploy.cli")]
    assert not wrong, wrong


def test_the_core_never_imports_the_cli_and_no_layer_at_module_level():
    wrong = [(m, i, top) for m, edges in GRAPH.items() if layer(m) == "core" and m != "boomdeploy.__main__"
             for i, top in edges if layer(i) == "boomdeploy.cli" or (top and layer(i) != "core")]
    assert not wrong, wrong


def test_only_the_cli_imports_the_cli():
    wrong = [(m, i) for m, edges in GRAPH.items() if layer(m) not in ("boomdeploy.cli",)
             and m != "boomdeploy.__main__" for i, _ in edges if layer(i) == "boomdeploy.cli"]
    assert not wrong, wrong


def test_the_graph_reads_every_module():
    assert {"boomdeploy.case", "boomdeploy.reduced.solve", "boomdeploy.models.run",
            "boomdeploy.compare.engines"} <= MODULES
    assert ("boomdeploy.case", True) in GRAPH["boomdeploy.reduced.solve"]      # a relative import resolved


def cycles(graph: dict) -> list:
    """The import cycles of ``graph`` ({module: [imported module, ...]}), each as a path."""
    found, state = [], {}

    def visit(m, path):
        state[m] = "open"
        for n in graph.get(m, ()):
            if state.get(n) == "open":
                found.append(path[path.index(n):] + [n])
            elif n not in state:
                visit(n, path + [n])
        state[m] = "done"

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])
    return found


def test_no_import_cycle_anywhere():
    """Every import counted, the lazy ones inside functions too (case and scenario, and the three
    engine modules, once imported each other)."""
    graph = {m: sorted({i for i, _ in edges if i in MODULES and i != m}) for m, edges in GRAPH.items()}
    assert cycles(graph) == []
    assert cycles({"a": ["b"], "b": ["c"], "c": ["a"]}) == [["a", "b", "c", "a"]]       # the finder finds one


def test_no_module_imports_another_modules_private_name():
    private = [(name, node.module, a.name) for name, _, path in modules()
               for node in ast.walk(ast.parse(path.read_text())) if isinstance(node, ast.ImportFrom)
               for a in node.names if a.name.startswith("_") and not a.name.startswith("__")]
    assert not private, private
