"""The stages of ``reproduce``, declared once (``STAGES``), and the driver that runs them.

Each stage is a record: its title on the progress line, the function that computes it and queues
its figures and tables, and whether its runs are known beforehand.  The progress display counts
``len(STAGES)`` and the tests read the same tuple, so a new figure is one function and one entry
(and its name in the tests' list of drawings, tests/test_reproduce.py FIGURES).
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from ...cost import check_workers
from ...provenance import stamp
from .. import manifest
from ..files import atomic_write
from ..progress import Progress
from .claims import Claim, check
from .deployment import do_figs56
from .errata import errata_consequences
from .evidence import Damping, Deployments, Evidence, Moments, RigidTimes, Thresholds
from .figs import do_fig3, do_fig4, do_fig7, do_fig8, do_fig9, do_ritz
from .one_mode import one_mode_vs_full
from .plan import FULL, QUICK, Plan, plan_name
from .run import Run
from .threshold import do_threshold_map


@dataclass
class Found:
    """What the stages computed, filled in their order: the claims' evidence, then the claims."""

    deployments: Deployments | None = None
    rigid: RigidTimes | None = None
    damping: Damping | None = None
    moments: Moments | None = None
    thresholds: Thresholds | None = None
    claims: list[Claim] | None = None


@dataclass(frozen=True)
class Stage:
    """One stage: ``title`` on the progress line (``{figures}``: the figures queued so far),
    ``do(run, found)``, and ``open_ended`` when its runs follow from its own results."""

    title: str
    do: Callable[[Run, Found], None]
    open_ended: bool = False


def _figs34(run: Run, found: Found) -> None:
    do_fig3(run)
    do_fig4(run)


def _figs56(run: Run, found: Found) -> None:
    found.deployments = do_figs56(run)


def _fig7(run: Run, found: Found) -> None:
    found.rigid = do_fig7(run)


def _fig8(run: Run, found: Found) -> None:
    found.damping = do_fig8(run)


def _fig9(run: Run, found: Found) -> None:
    found.moments = do_fig9(run)


def _ritz(run: Run, found: Found) -> None:
    do_ritz(run)


def _threshold_map(run: Run, found: Found) -> None:
    found.thresholds = do_threshold_map(run)


def _claims(run: Run, found: Found) -> None:
    evidence = Evidence.gather(run.plan.large_k, deployments=found.deployments, rigid=found.rigid,
                               damping=found.damping, moments=found.moments, thresholds=found.thresholds)
    found.claims = check(evidence)
    run.table([c.row() for c in found.claims], "claims", "The memo's claims checked", {})
    run.table(errata_consequences(), "errata_consequences", "Errata: numerical consequences (docs/errata.md)", {})


def _one_mode(run: Run, found: Found) -> None:
    one_mode_vs_full(run)


def _draw(run: Run, found: Found) -> None:
    run.render()


STAGES = (
    Stage("figs 3-4: frequencies and linear theta histories", _figs34),
    Stage("figs 5-6: deployments of the 5 levels and the Exudyn meshes over k", _figs56),
    Stage("fig 7: rigid deployment time over m_R", _fig7),
    Stage("fig 8: root damping (f4 and Exudyn histories)", _fig8),
    Stage("fig 9: peak root moment after lock-up", _fig9),
    Stage("ritz: tau_D and w_lock against k for several N, with the Exudyn band", _ritz),
    Stage("threshold map: k* over (m_R, m_T) for f4, linear, ritz and Exudyn", _threshold_map, open_ended=True),
    Stage("claims report and errata consequences", _claims),
    Stage("one mode against the full model", _one_mode),
    Stage("figures: drawing {figures} (those whose data changed)", _draw),
)
"""Every stage of a reproduce run, in order."""


def reproduce(out: str | Path, plan: Plan = FULL, *, workers: int | None = None, progress: bool = True) -> Path:
    """Regenerate everything into ``out``; returns the path of the index page.  ``progress``: show
    the stage being computed, its runs done of all and the time left on stderr (compare/progress.py).
    When ``out`` holds the files of a finished run of this plan by this source and these libraries,
    unchanged (compare/manifest.py), nothing is recomputed or rewritten."""
    if workers is not None:
        check_workers("workers", workers)
    done = manifest.fresh(out, plan_name(plan))
    if done is not None:
        return done
    t0 = time.perf_counter()
    run = Run(Path(out), plan, workers, Progress(stages=len(STAGES), enabled=progress))
    run.out.mkdir(parents=True, exist_ok=True)
    found = Found()
    with run, run.progress:
        for stage in STAGES:
            run.progress.stage(stage.title.format(figures=len(run.figures)), open_ended=stage.open_ended)
            stage.do(run, found)
    elapsed = time.perf_counter() - t0
    index = run.out / "index.md"
    atomic_write(index, _index(run, found.claims, elapsed))
    manifest.write(run.out, plan_name(plan), ["index.md", *(f"{name}.{ext}" for kind, name, _ in run.files
                                                            for ext in (("png", "pdf") if kind == "figure" else ("csv", "md")))])
    return index


def _index(run: Run, claim_rows, elapsed) -> str:
    lines = ["# NASA TM-87617 reproduced by boomdeploy", "",
             f"Made by boomdeploy {stamp()['boomdeploy']} (exudyn {stamp()['exudyn']}, numpy {stamp()['numpy']}, "
             f"scipy {stamp()['scipy']}) in {elapsed:.0f} s; plan: "
             f"{'quick' if run.plan == QUICK else 'full' if run.plan == FULL else 'custom'}.", "",
             "## Claims", "",
             "Each claim that does not agree gives its cause: the memo is wrong (with its erratum of "
             "docs/errata.md, or the numbers), or the model cannot reach the claim (and why).", "",
             "| claim | verdict | cause |", "|---|---|---|"]
    cell = lambda text: str(text).replace("|", "\\|")     # noqa: E731  (|w/L| inside a table cell)
    lines += [f"| {c.id}: {cell(c.claim)} | {c.verdict.value}"
              + (f" (warning: {cell(c.warnings)})" if c.warnings else "") + f" | {cell(c.cause or '')} |"
              for c in claim_rows]
    lines += ["", "Details: [claims.md](claims.md), [claims.csv](claims.csv).", "", "## Figures and tables", ""]
    for kind, name, caption in run.files:
        if kind == "figure":
            lines += [f"### {caption}", "", f"![{name}]({name}.png)", "", f"[PNG]({name}.png) · [PDF]({name}.pdf)", ""]
        else:
            lines += [f"- {caption}: [{name}.md]({name}.md), [{name}.csv]({name}.csv)"]
    return "\n".join(lines) + "\n"
