"""The teaching notebooks (notebooks/*.py, jupytext percent scripts): well-formed, each one runs
from top to bottom, and the sliders of notebook 05 drive its callback without a browser.

The kernel is "python3" as jupyter_client resolves it: ipykernel installs that spec into the
venv, with the command "python", which jupyter_client replaces by the interpreter running the
test (sys.executable). test_kernel_is_this_interpreter checks that this holds, so the notebooks
run against the same installed boomdeploy as the rest of the suite and nothing is registered
globally. Each notebook runs with an empty temporary working directory, so a stray file cannot
land in the repository (and is reported). The executions are shared with the site's test
(tests/conftest.py).
"""
from __future__ import annotations

import re
import sys
from pathlib import Path

import jupytext
import nbformat
import pytest

from boomdeploy import Case
from boomdeploy.reduced import deploy
from conftest import load_build_site

NOTEBOOKS = load_build_site().NOTEBOOKS


def test_there_are_notebooks_and_no_stored_ipynb():
    folder = NOTEBOOKS[0].parent
    assert [p.name for p in NOTEBOOKS] == ["01_parameters.py", "02_reduced_equations.py", "03_exudyn_model.py",
                                           "04_benchmark_an_engine.py", "05_explore_parameters.py"]
    assert not list(folder.glob("*.ipynb")), "the repository holds the scripts, not .ipynb files"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_script_is_a_canonical_percent_notebook(path):
    """What jupytext reads back writes the same text: cells, Markdown and code survive an edit
    in Jupyter (with jupytext) or in a text editor unchanged."""
    text = path.read_text()
    nb = jupytext.reads(text, fmt="py:percent")
    nbformat.validate(nb)
    assert jupytext.writes(nb, fmt="py:percent") == text
    kinds = {c.cell_type for c in nb.cells}
    assert kinds == {"markdown", "code"} and nb.cells[0].cell_type == "markdown"
    assert nb.cells[0].source.startswith("# "), "the first cell is the notebook's title"


def test_kernel_is_this_interpreter(tmp_path):
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell("import sys; print(sys.executable)")])
    load_build_site().execute(nb, tmp_path)
    printed = nb.cells[0].outputs[0]["text"].strip()
    assert Path(printed).resolve() == Path(sys.executable).resolve()


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
@pytest.mark.slow
def test_notebook_runs(path, executed_notebooks):
    run = executed_notebooks[path.name]
    assert run.error is None, f"{path.name} failed:\n{run.error}"
    assert not run.stray_files, f"{path.name} wrote files: {run.stray_files}"
    print(f"{path.name}: {run.seconds:.1f} s")


def _text(cell) -> str:
    return "".join(o.get("text", "") for o in cell.outputs if o.get("output_type") == "stream")


def test_sliders_drive_the_callback(executed_notebooks):
    """Notebook 05 moves its k, m_T and zeta sliders from code; each move must have run the
    callback on the new case: the printed f4 results are those of a direct deployment."""
    nb = executed_notebooks["05_explore_parameters.py"].notebook
    widget_cells = [c for c in nb.cells if c.cell_type == "code" and any(
        "application/vnd.jupyter.widget-view+json" in o.get("data", {}) for o in c.outputs)]
    assert len(widget_cells) == 1, "the slider widget is displayed once"
    tour = next(c for c in nb.cells if c.cell_type == "code" and "slider.value = value" in c.source)
    lines = [line for line in _text(tour).splitlines() if line.startswith("after ")]
    expected = [Case(k=10.0), Case(k=10.0, m_T=2.0), Case(k=10.0, m_T=2.0, zeta=0.05)]
    assert len(lines) == len(expected)
    for line, case in zip(lines, expected):
        m = re.search(r"k = (\S+), m_T = (\S+), zeta = (\S+): tau_D = (\S+), w_lock = (\S+)", line)
        assert m, line
        assert [float(m[i]) for i in (1, 2, 3)] == pytest.approx([case.k, case.m_T, case.zeta])
        r = deploy(case, "f4")
        assert float(m[4]) == pytest.approx(r.tau_D, abs=1e-6) and float(m[5]) == pytest.approx(r.w_lock, abs=1e-6)
    # the physics the tour's last cell states: past the threshold the boom locks before the rigid
    # tau_D = pi/2; a heavier tip deflects more; damping slows the deployment
    r1, r2, r3 = (deploy(c, "f4") for c in expected)
    assert r1.tau_D < 1.0 and abs(r2.w_lock) > abs(r1.w_lock) and r3.tau_D > r2.tau_D
