"""The documentation site: built in strict mode (no broken link or reference) from the docs, the
notebooks as executed by their tests and the figures of the `reproduce --quick` run of the
reproduce tests, then opened page by page in headless Chromium (Debian's package; `make test`
installs it): every page loads, every image on it has loaded, the notebooks' formulas are typeset
(MathJax served with the site), and a screenshot of the front page is left for people to look at
in build/site-test/screenshot.png.
"""
from __future__ import annotations

import shutil
import struct
from pathlib import Path

import pytest

from conftest import ROOT, load_build_site

SITE = ROOT / "build" / "site-test"


@pytest.fixture(scope="module")
def site(executed_notebooks, reproduce_quick) -> Path:
    if SITE.exists():
        shutil.rmtree(SITE)
    return load_build_site().build(SITE, gallery=reproduce_quick,
                                   executed={name: e.notebook for name, e in executed_notebooks.items()})


@pytest.fixture(scope="module")
def checks(site):
    build_site = load_build_site()
    assert Path(build_site.CHROMIUM).exists(), "Debian's chromium is missing: `make test` installs it (as root)"
    return {c.page: c for c in build_site.check_in_browser(site, site / "screenshot.png")}


@pytest.mark.slow
def test_the_site_has_every_part(site):
    pages = {p.relative_to(site).as_posix() for p in site.rglob("*.html")}
    notebooks = {f"notebooks/{p.stem}.html" for p in load_build_site().NOTEBOOKS}
    docs = {f"{p.stem}.html" for p in (ROOT / "docs").glob("*.md")}
    api = {f"api/{p.stem}.html" for p in (ROOT / "docs" / "api").glob("*.md")}
    assert {"index.html", "gallery/index.html", "gallery/claims.html"} | notebooks | docs | api <= pages
    assert (site / "mathjax" / "MathJax.js").exists()
    # the API reference is read from the source: the engine's docstring is on its page
    assert "Deploy ``case`` on one reduced level" in (site / "api" / "reduced.html").read_text() or \
        "Deploy <code>case</code> on one reduced level" in (site / "api" / "reduced.html").read_text()


@pytest.mark.slow
def test_every_page_loads_with_its_images(checks):
    assert len(checks) >= 20
    bad = {p: (c.status, c.broken) for p, c in checks.items() if c.status != 200 or c.broken}
    assert not bad, bad


@pytest.mark.slow
def test_the_gallery_shows_every_figure_of_the_run(checks, reproduce_quick):
    figures = list(reproduce_quick.glob("*.png"))
    assert checks["gallery/index.html"].images == len(figures) >= 16
    assert checks["index.html"].images >= 1


def test_notebook_pages_show_their_plots_and_formulas(checks):
    for name in ("01_parameters", "02_reduced_equations", "05_explore_parameters"):
        c = checks[f"notebooks/{name}.html"]
        assert c.images >= 1, f"{name}: no plot"
        assert c.formulas, f"{name}: formulas not typeset"


def test_front_page_screenshot(checks, site):
    shot = site / "screenshot.png"
    head = shot.read_bytes()[:24]
    assert head[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", head[16:24])
    assert (width, height) == (1280, 900) and shot.stat().st_size > 50_000
    print(f"screenshot of the front page: {shot}")
