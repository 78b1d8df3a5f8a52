"""Build the documentation site into site/ (MkDocs, strict), and check it in headless Chromium.

    .venv/bin/python docs/build_site.py            # build only
    .venv/bin/python docs/build_site.py --check    # and open every page in Chromium (`make site`)

The site is docs/*.md plus generated parts (git-ignored), made or staged before MkDocs runs:

- docs/gallery/: the figures, tables and claims report of `boomdeploy reproduce --quick`, run into
  build/gallery/ (its cache makes a rebuild cheap) unless ``--gallery DIR`` names a finished run;
- docs/notebooks/: the teaching notebooks (notebooks/*.py, jupytext percent scripts), executed,
  as .ipynb files that mkdocs-jupyter renders;
- site/mathjax/: MathJax for the notebooks' formulas (from jupyter-server-mathjax), copied in
  after the build, so that no page needs the network;
- build/api-src/boomdeploy/: a tree of links that puts reduced/, models/ and compare/ where their
  import names say (boomdeploy.reduced, ...), for mkdocstrings' static reading of the source.

``--check`` serves the site on 127.0.0.1, opens every page in Debian's Chromium (playwright
drives it; it downloads no browser), checks that each page loads and every image on it has
loaded (naturalWidth > 0), and writes a screenshot of the front page to SITE/screenshot.png.
tests/test_site.py does the same through these functions.
"""
from __future__ import annotations

import argparse
import contextlib
import functools
import http.server
import shutil
import sys
import threading
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.py"))
CHROMIUM = "/usr/bin/chromium"                          # Debian's package `chromium`
KERNEL = "python3"     # ipykernel's spec in the venv; jupyter_client runs it with this interpreter
CELL_TIMEOUT = 300     # s per notebook cell
GALLERY_FILES = ("*.png", "*.pdf", "*.md", "*.csv")     # everything reproduce writes but its cache


# ------------------------------------------------------------------------------- notebooks

def execute(nb, cwd: Path):
    """Run a notebook (nbformat node) from top to bottom in a new kernel with working directory
    ``cwd``; its outputs are filled in.  Raises nbclient's CellExecutionError on a failing cell."""
    import nbclient

    client = nbclient.NotebookClient(nb, kernel_name=KERNEL, timeout=CELL_TIMEOUT, shutdown_kernel="immediate",
                                     resources={"metadata": {"path": str(cwd)}})
    client.widget_registry["@jupyter-widgets/output"]["OutputModel"] = _output_widget()
    client.execute()
    return nb


@functools.cache
def _output_widget():
    """nbclient's stand-in for an ipywidgets Output widget (notebook 05's ``interactive`` has one),
    keeping what it captures in the notebook's widget state but sending nothing back to the kernel.

    nbclient's own sends the captured outputs back on the shell socket while it is waiting for the
    cell's execute_reply on that same socket; when the reply comes in during the send (a loaded
    machine: the fresh-clone CI run), its poll of the socket misses the message and wakes only
    at the cell timeout, CELL_TIMEOUT (notebook 05 took ~300 s there, 5 s elsewhere; nbclient
    issue #312).  No kernel of ours reads that state back, so not sending it loses nothing."""
    from nbclient.output_widget import OutputWidget

    class CapturedOutput(OutputWidget):
        def sync_state(self) -> None:
            pass

    return CapturedOutput


def write_executed(dest: Path, executed: dict | None = None) -> None:
    """The executed notebooks as dest/NAME.ipynb: from ``executed`` ({script name: notebook}),
    or run here, each in an empty temporary folder."""
    import tempfile

    import jupytext
    import nbformat

    dest.mkdir(parents=True, exist_ok=True)
    for path in NOTEBOOKS:
        if executed is not None:
            nb = executed[path.name]
        else:
            print(f"running {path.name}", file=sys.stderr)
            with tempfile.TemporaryDirectory() as cwd:
                nb = execute(jupytext.read(path), Path(cwd))
        nbformat.write(nb, dest / f"{path.stem}.ipynb")


# --------------------------------------------------------------------------------- gallery

def make_gallery() -> Path:
    """A `reproduce --quick` run into build/gallery/ (cached: a rerun recomputes nothing)."""
    from boomdeploy.compare.reproduce import QUICK, reproduce

    out = ROOT / "build" / "gallery"
    reproduce(out, QUICK)
    return out


def stage_gallery(src: Path, dest: Path) -> None:
    """Copy a reproduce run's figures and tables into ``dest``, its index page with a note on
    where it comes from."""
    for pattern in GALLERY_FILES:
        for f in src.glob(pattern):
            shutil.copy2(f, dest / f.name)
    index = (dest / "index.md").read_text().splitlines()
    note = ['', '!!! note "Where this page comes from"',
            "    Every figure and table below, and the claims verdicts, were computed when this site was built,",
            "    by `boomdeploy reproduce` (the plan is named in the first line; `quick` means coarse grids and",
            "    meshes). `make run` makes the full set in `out/`; [reproducing the memo](../reproduce.md)",
            "    says what it finds."]
    (dest / "index.md").write_text("\n".join(index[:1] + note + index[1:]) + "\n")


# ------------------------------------------------------------------------------------- API

def api_tree() -> Path:
    """build/api-src/boomdeploy: links to boomdeploy/'s files and to the three code folders,
    laid out as the import names say (pyproject's package-dir mapping)."""
    top = ROOT / "build" / "api-src"
    pkg = top / "boomdeploy"
    if top.exists():
        shutil.rmtree(top)
    pkg.mkdir(parents=True)
    for f in (ROOT / "boomdeploy").iterdir():       # its modules and subpackages (scenario/, ...)
        if f.suffix == ".py" or (f / "__init__.py").is_file():
            (pkg / f.name).symlink_to(f, target_is_directory=f.is_dir())
    for sub in ("reduced", "models", "compare"):
        (pkg / sub).symlink_to(ROOT / sub, target_is_directory=True)
    return top


# ------------------------------------------------------------------------------------ build

def build(site: Path, gallery: Path | None = None, executed: dict | None = None) -> Path:
    """Stage the generated parts and run `mkdocs build --strict` into ``site``."""
    from mkdocs.commands.build import build as mkdocs_build
    from mkdocs.config import load_config

    for name in ("gallery", "notebooks"):
        d = DOCS / name
        if d.exists():
            shutil.rmtree(d)
        d.mkdir()
    stage_gallery(gallery if gallery is not None else make_gallery(), DOCS / "gallery")
    write_executed(DOCS / "notebooks", executed)
    api_tree()
    config = load_config(str(ROOT / "mkdocs.yml"), site_dir=str(site), strict=True)
    mkdocs_build(config)
    shutil.copytree(mathjax_dir(), site / "mathjax", dirs_exist_ok=True)    # the notebooks' formulas, offline
    return site


def mathjax_dir() -> Path:
    """MathJax 2 as the package jupyter-server-mathjax ships it."""
    import jupyter_server_mathjax

    return Path(jupyter_server_mathjax.__file__).parent / "static"


# ------------------------------------------------------------------------------------ check

@dataclass(frozen=True)
class PageCheck:
    """One page opened in the browser: HTTP status, the images on it and those that did not load,
    and the formulas MathJax typeset (None: the page has no MathJax)."""

    page: str
    status: int
    images: int
    broken: tuple
    formulas: int | None


@contextlib.contextmanager
def serve(site: Path):
    """The site on an HTTP server at 127.0.0.1 (a free port); yields its base URL."""
    handler = functools.partial(_QuietHandler, directory=str(site))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


# Chromium as root, with no network but loopback: no sandbox, nothing fetched in the background.
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--disable-quic"]

_IMAGES = """() => Array.from(document.images).map(i => [i.currentSrc || i.src, i.complete && i.naturalWidth > 0])"""


def check_in_browser(site: Path, screenshot: Path) -> list[PageCheck]:
    """Open every HTML page of ``site`` in headless Chromium; a screenshot of the front page."""
    from playwright.sync_api import TimeoutError as PlaywrightTimeout
    from playwright.sync_api import sync_playwright

    pages = sorted(p.relative_to(site).as_posix() for p in site.rglob("*.html") if p.name != "404.html")
    checks = []
    with serve(site) as base, sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        # nothing outside this machine: a page must not depend on the network
        page.route("**/*", lambda route: route.continue_() if route.request.url.startswith(base)
                   else route.abort())
        for rel in pages:
            response = page.goto(base + rel, wait_until="load")
            images = page.evaluate(_IMAGES)
            formulas = None
            if page.locator("script[src*='MathJax.js']").count():
                with contextlib.suppress(PlaywrightTimeout):     # none typeset: formulas = 0
                    page.wait_for_selector(".MathJax, .MathJax_Display", state="attached", timeout=20_000)
                formulas = page.locator(".MathJax, .MathJax_Display").count()
            checks.append(PageCheck(rel, response.status if response else 0, len(images),
                                    tuple(src for src, ok in images if not ok), formulas))
            if rel == "index.html":
                page.screenshot(path=str(screenshot), full_page=False)
        browser.close()
    return checks


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--site", default=str(ROOT / "site"), help="output folder (default site/)")
    ap.add_argument("--gallery", help="a finished `boomdeploy reproduce` folder to show instead of a new quick run")
    ap.add_argument("--check", action="store_true", help="open every page in headless Chromium, screenshot")
    args = ap.parse_args()
    site = build(Path(args.site), Path(args.gallery) if args.gallery else None)
    print(f"site built: {site / 'index.html'}")
    if args.check:
        checks = check_in_browser(site, site / "screenshot.png")
        bad = [c for c in checks if c.status != 200 or c.broken or c.formulas == 0]
        for c in bad:
            print(f"{c.page}: HTTP {c.status}, images not loaded: {', '.join(c.broken) or '-'}, "
                  f"formulas typeset: {c.formulas}")
        print(f"{len(checks)} pages opened, {sum(c.images for c in checks)} images, {len(bad)} with problems; "
              f"screenshot: {site / 'screenshot.png'}")
        return 1 if bad else 0
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
