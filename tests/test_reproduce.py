"""`boomdeploy reproduce --quick`: every figure and table made, linked, and made of the engines' numbers."""
import csv
import math
import re

import pytest

from boomdeploy import Case
from boomdeploy.cli import main
from boomdeploy.compare.reproduce import QUICK, STAGES
from boomdeploy.reduced import closed_form as cf
from boomdeploy.reduced import deploy

FIGURES = ("fig3_frequencies", "fig4_theta_histories", "fig5a_tau_D", "fig5b_tau_D_levels", "fig6a_w_lock",
           "fig6b_w_lock_levels", "fig7_rigid_tau_D", "fig8_damping", "fig9_root_moment",
           *(f"threshold_map_{e}_{c}" for e in ("f4", "linear", "ritz", "exudyn") for c in ("deflection", "deploy_time")),
           "one_mode_vs_full", "ritz_tau_D", "ritz_w_lock")
TABLES = ("claims", "errata_consequences", "figs5_6_data", "fig7_data", "fig9_data", "threshold_map",
          "one_mode_vs_full", "ritz_data")


def rows(path):
    return list(csv.DictReader(line for line in path.open() if not line.startswith("#")))


@pytest.fixture(scope="module")
def out(reproduce_quick):
    """The session's `reproduce --quick -q --workers 2` run (tests/conftest.py; the site shows it)."""
    return reproduce_quick


@pytest.mark.slow
def test_every_figure_and_table_is_written_and_linked(out):
    index = (out / "index.md").read_text()
    for name in FIGURES:
        assert (out / f"{name}.png").stat().st_size > 10_000 and (out / f"{name}.pdf").exists()
        assert f"]({name}.png)" in index and f"]({name}.pdf)" in index
    for name in TABLES:
        assert (out / f"{name}.csv").exists() and f"]({name}.md)" in index
        head = [line for line in (out / f"{name}.csv").read_text().splitlines() if line.startswith("# ")]
        assert any(line.startswith("# provenance:") and '"boomdeploy": "0.1.0"' in line for line in head)
        assert any(line.startswith("# plan:") for line in head)


def test_claims_are_computed_with_a_verdict_each(out):
    claims = rows(out / "claims.csv")
    assert [c["id"] for c in claims] == [f"C{i}" for i in range(1, 19)]
    assert {c["verdict"] for c in claims} <= {"agrees", "partly", "disagrees"}
    assert all(re.search(r"\d", c["ours"]) for c in claims)
    by = {c["id"]: c for c in claims}
    # spot checks against direct computations
    assert f"{deploy(Case(1e4), 'linear').tau_D:.4g}" in by["C2"]["ours"]
    assert by["C15"]["verdict"] == "agrees"          # sqrt(k) holds exactly for the rigid deployment


def test_figure_data_are_the_engines_numbers(out):
    data = {float(r["k"]): r for r in rows(out / "figs5_6_data.csv")}
    for k in (0.01, 1.0, 100.0):
        r = deploy(Case(k), "f4")
        assert float(data[k]["tau_D_f4"]) == pytest.approx(r.tau_D, rel=1e-9)
        assert float(data[k]["w_lock_f4"]) == pytest.approx(r.w_lock, rel=1e-9)
    fig7 = rows(out / "fig7_data.csv")
    for r in fig7:
        assert float(r["tau_D"]) == pytest.approx(cf.rigid_lock(Case(1.0, m_T=float(r["m_T"]), m_R=float(r["m_R"]))).tau_D)
    for r in rows(out / "ritz_data.csv"):
        d = deploy(Case(float(r["k"]), zeta=0.02), "ritz", modes=4)
        assert float(r["tau_D_ritz4"]) == pytest.approx(d.tau_D, rel=1e-9)
    err = {r["erratum"] + r["quantity"]: r for r in rows(out / "errata_consequences.csv")}
    assert any("unstable" in r["printed"] for r in err.values())


def test_rerun_reads_the_cache(out, capsys):
    import time

    from boomdeploy.compare import manifest

    (out / manifest.NAME).unlink()      # else the manifest says nothing changed (the next test)
    made = {name: (out / f"{name}.png").stat().st_mtime_ns for name in FIGURES}
    t = time.perf_counter()
    assert main(["reproduce", "--quick", "--out", str(out), "--workers", "1"]) == 0
    assert time.perf_counter() - t < 60
    # the progress display, not on a terminal here: one plain line per stage, every sweep point cached
    lines = capsys.readouterr().err.splitlines()
    n = len(STAGES)
    assert [line.split("]")[0] + "]" for line in lines] == [f"[{i}/{n}]" for i in range(1, n + 1)]
    assert "\r" not in "".join(lines)
    assert [line.split("] ")[1].split(":")[0] for line in lines] == [s.title.split(":")[0] for s in STAGES]
    # the same data: no figure drawn again
    assert {name: (out / f"{name}.png").stat().st_mtime_ns for name in FIGURES} == made
    figs56 = next(i for i, s in enumerate(STAGES) if s.title.startswith("figs 5-6"))
    runs = re.search(r"figs 5-6.*: (\d+) runs \((\d+) cached\)", lines[figs56])
    assert runs and runs[1] == runs[2] == str(len(QUICK.k_grid) * (5 + len(QUICK.exudyn)))
    row = rows(out / "threshold_map.csv")[0]
    assert not math.isnan(float(row["k_star_f4_deflection"])) and not math.isnan(float(row["k_star_f4_deploy_time"]))
    assert (out / manifest.NAME).exists()


@pytest.mark.slow
def test_unchanged_rerun_checks_hashes_only(out, capsys):
    """With the manifest of a finished run of the same plan, source and libraries, and every file
    unchanged, a rerun imports no numerical library and rewrites nothing; a missing output makes
    it go through the cache again, which writes that file back."""
    import json
    import subprocess
    import sys

    made = {p.name: p.stat().st_mtime_ns for p in out.iterdir() if p.is_file()}
    code = ("import sys; from boomdeploy.cli import main; "
            f"assert main(['reproduce', '--quick', '--out', {str(out)!r}]) == 0; "
            "print(sorted(m for m in ('numba', 'scipy', 'matplotlib', 'exudyn', 'sympy') if m in sys.modules))")
    printed = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert "is up to date" in printed and json.loads(printed.splitlines()[-1].replace("'", '"')) == []
    assert {p.name: p.stat().st_mtime_ns for p in out.iterdir() if p.is_file()} == made
    (out / "fig3_frequencies.png").unlink()
    assert main(["reproduce", "--quick", "--out", str(out), "-q", "--workers", "1"]) == 0
    assert "wrote" in capsys.readouterr().out and (out / "fig3_frequencies.png").stat().st_size > 10_000


def test_threshold_criteria_follow_their_definitions(out):
    """At each k* the engine is past the threshold just above it and not just below it."""
    from boomdeploy.compare.engines import ReducedEngine
    from boomdeploy.compare.records import EngineId, SweepRecord
    from boomdeploy.compare.reproduce import QUICK, beyond

    for r in rows(out / "threshold_map.csv"):
        case = dict(m_T=float(r["m_T"]), m_R=float(r["m_R"]))
        k = float(r["k_star_f4_deflection"])
        ratio = (QUICK.map_scan[1] / QUICK.map_scan[0]) ** (0.5 ** (QUICK.map_bisections + 1))  # k*: the bracket's mid
        above, below = deploy(Case(k * ratio, **case), "f4"), deploy(Case(k / ratio, **case), "f4")
        tau_Dr = float(r["tau_Dr"])
        as_record = lambda d: SweepRecord.of(d, EngineId.of(ReducedEngine("f4")))  # noqa: E731
        assert beyond("deflection", as_record(above), tau_Dr) and not beyond("deflection", as_record(below), tau_Dr)


def test_post_lock_runs_give_the_deployments_of_figs_5_6(out):
    """Where fig 9's post-lock runs stand in for the deployments of figs 5-6, their tau_D and
    w_lock are those of a deployment-only run (the same steps up to lock-up)."""
    from boomdeploy.compare.engines import ExudynEngine

    data = {float(r["k"]): r for r in rows(out / "figs5_6_data.csv")}
    n, dt = QUICK.exudyn[-1]
    for k in QUICK.k_moment:
        d = ExudynEngine(n, dt, estimate=False)(Case(k))
        assert float(data[k]["tau_D_exudyn"]) == pytest.approx(d.tau_D, rel=1e-9)   # the table keeps 10 digits
        assert float(data[k]["w_lock_exudyn"]) == pytest.approx(d.w_lock, rel=1e-9)


def test_guided_threshold_scan_finds_the_full_scans_k_star(tmp_path):
    """The ritz map's scan, narrowed to the window around the f4 and linear k* (reproduce.GUIDES),
    finds the k* of the whole scan in every cell and for both criteria, from fewer runs."""
    from boomdeploy.compare.engines import ReducedEngine
    from boomdeploy.compare.reproduce import Run, threshold

    cells = [(m_R, m_T) for m_T in QUICK.map_m_T for m_R in QUICK.map_m_R]
    guides = [m for name in ("f4", "linear")
              for m in threshold(Run(tmp_path / "g", QUICK, 1), lambda n=name: ReducedEngine(n), cells).values()]
    full, narrow = Run(tmp_path / "full", QUICK, 1), Run(tmp_path / "narrow", QUICK, 1)
    whole = threshold(full, lambda: ReducedEngine("ritz"), cells)
    guided = threshold(narrow, lambda: ReducedEngine("ritz"), cells, guides)
    assert guided == whole
    runs = {name: len(list((tmp_path / name / "cache").glob("*.json"))) for name in ("full", "narrow")}
    assert runs["narrow"] < runs["full"]


@pytest.mark.slow
def test_a_new_stage_is_one_entry_in_STAGES(out, tmp_path, monkeypatch, capsys):
    """A figure added as one Stage record is computed, counted in the progress display, drawn and
    linked from the index, with no other edit (a copy of the session's run: its cache is warm)."""
    import shutil
    from functools import partial

    import numpy as np

    from boomdeploy.compare import figures, manifest
    from boomdeploy.compare.reproduce import Stage, reproduce, stages

    def toy(run, found):
        tau = np.linspace(0, 2, 50)
        run.save(partial(figures.fig4, tau, {"k = 1": tau}, {"k = 1": 1.5}), "toy_figure", "A toy figure")

    copy = tmp_path / "out"
    shutil.copytree(out, copy)
    (copy / manifest.NAME).unlink(missing_ok=True)
    added = (*STAGES[:-1], Stage("toy: one more figure", toy), STAGES[-1])
    monkeypatch.setattr(stages, "STAGES", added)
    reproduce(copy, QUICK, workers=1, progress=True)
    lines = capsys.readouterr().err.splitlines()
    n = len(added)
    assert [line.split("]")[0] + "]" for line in lines] == [f"[{i}/{n}]" for i in range(1, n + 1)]
    assert lines[-2].startswith(f"[{n - 1}/{n}] toy: one more figure")
    assert (copy / "toy_figure.png").stat().st_size > 1000 and "](toy_figure.png)" in (copy / "index.md").read_text()
