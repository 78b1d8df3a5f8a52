"""The memo's figures drawn from computed data: pure functions from arrays to matplotlib Figures.

One style for all (``STYLE``); symbols on the axes as in the memo.  Saving is the caller's.  A
leaf: it builds ``matplotlib.figure.Figure`` objects (the object-oriented API, no pyplot), so it
neither needs nor sets a backend and draws the same headless or not.

Every figure keeps to three rules, checked by tests/test_hardening_reproduce.py: the y limits are
the data's (``errorbars_within``: an error bar beyond them is cut at the axis and marked there);
the legend covers no data (``place_legend``: inside where a place is free, else outside); every
line is in the legend or deliberately left out of it (label ``NOLEGEND``).
"""
from __future__ import annotations

import math

import matplotlib
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..reduced.levels import REGISTRY

STYLE = {"figure.figsize": (6.4, 4.2), "font.size": 10, "axes.grid": True, "grid.alpha": 0.3,
         "legend.fontsize": 8.5, "legend.frameon": False, "lines.linewidth": 1.4, "savefig.bbox": "tight",
         "axes.spines.top": False, "axes.spines.right": False}
COLORS = {"exudyn": "k", **{lv.name: lv.color for lv in REGISTRY}}
DASHED = {lv.name for lv in REGISTRY if lv.dashed}   # the memo draws the rigid-deployment curve dashed
LABELS = {"exudyn": "exact (Exudyn ANCF)", **{lv.name: lv.label for lv in REGISTRY}}
NOLEGEND = "_nolegend_"     # matplotlib's label for an artist left out of the legend on purpose
CLIPPED = "error bar beyond the axis, cut there"
LOCATIONS = ("best", "upper right", "upper left", "lower left", "lower right", "center right", "center left",
             "upper center", "lower center")


def _fig(title=None):
    fig = Figure()
    FigureCanvasAgg(fig)            # a canvas of its own: legend placement measures text (no backend)
    ax = fig.add_subplot()
    if title:
        ax.set_title(title, fontsize=10)
    return fig, ax


def errorbars_within(ax, x, y, yerr, label, **style):
    """Error bars that keep the y limits the data set: the limits are fixed from what ``ax`` holds
    and the points (x, y); a bar beyond them is cut at the axis and a triangle drawn there, pointing
    out, labelled ``CLIPPED`` in the legend.  Returns the number of bars cut."""
    x, y, e = (np.asarray(a, dtype=float) for a in (x, y, yerr))
    ok = np.isfinite(x) & np.isfinite(y)
    ax.update_datalim(np.column_stack([x[ok], y[ok]]))
    ax.autoscale_view()
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi)
    e = np.where(np.isfinite(e), e, 0.0)
    down, up = np.minimum(e, y - lo), np.minimum(e, hi - y)
    ax.errorbar(x, y, yerr=[down, up], label=label, **style)
    color = style.get("color", "k")
    cut = 0
    for edge, over, marker in ((lo, e > y - lo, "v"), (hi, e > hi - y, "^")):
        over &= ok
        if over.any():
            ax.plot(x[over], np.full(over.sum(), edge), ls="none", marker=marker, color=color, ms=6, clip_on=False,
                    zorder=6, label=CLIPPED if not cut else NOLEGEND)
            cut += int(over.sum())
    return cut


def _drawn(ax):
    """The display-space paths of what ``ax`` shows (lines, bands, bars), each as (path, points only)."""
    for line in ax.lines:
        if line.get_visible():
            path = line.get_transform().transform_path(line.get_path())
            yield path, line.get_linestyle() in ("None", "none", "", " ")
            if line.get_marker() not in (None, "None", "none", "", " "):
                yield path, True
    for coll in ax.collections:
        for path in coll.get_paths():
            yield coll.get_transform().transform_path(path), False


def covers_data(ax, legend) -> bool:
    """Whether ``legend``'s box covers anything ``ax`` draws (a line crossing it, a point or a band in it)."""
    box = legend.get_window_extent(ax.figure.canvas.get_renderer())
    for path, points in _drawn(ax):
        v = path.vertices[np.isfinite(path.vertices).all(axis=1)]
        if points:
            if box.count_contains(v):
                return True
        elif path.intersects_bbox(box, filled=False) or box.count_contains(v):
            return True
    return False


def place_legend(ax, **kw):
    """The legend where it covers no data: the first free place of ``LOCATIONS`` inside the axes,
    else outside them on the right."""
    for loc in LOCATIONS:
        legend = ax.legend(loc=loc, **kw)
        if not covers_data(ax, legend):
            return legend
    return ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0, **kw)


def fig3(k, omega_1, omega_2, omega_w, w_star):
    """Coupled frequencies of eq (9) against k, with their limits."""
    with matplotlib.rc_context(STYLE):
        fig, ax = _fig("Fig. 3  Nondimensional frequencies, eqs (12)-(13)")
        ax.loglog(k, omega_1, color="tab:blue", label=r"$\omega_1$ (coupled pendulum)")
        ax.loglog(k, omega_2, color="tab:red", label=r"$\omega_2$ (boom flexure)")
        ax.loglog(k, omega_w, ":", color="tab:gray", label=r"$\omega_w=\sqrt{3/(k I_{ww})}$")
        ax.loglog(k, w_star * omega_w, "--", color="tab:red", lw=0.8, label=r"$\omega^*\omega_w$ ($k\to 0$)")
        ax.axhline(w_star, ls="-.", color="tab:red", lw=0.8, label=r"$\omega^*$ ($k\to\infty$)")
        ax.axhline(1.0, ls="-.", color="tab:blue", lw=0.8, label=r"$\omega_\theta = 1$")
        ax.set_xlabel(r"$k = \bar k L / EI$")
        ax.set_ylabel(r"$\omega / \omega_p$")
        place_legend(ax)
        return fig


def fig4(tau, thetas: dict, tau_D: dict):
    """theta(tau) of eq (10) for two k and the rigid boom."""
    with matplotlib.rc_context(STYLE):
        fig, ax = _fig("Fig. 4  Root rotation during deployment (linear, eq 10)")
        for label, th in thetas.items():
            ax.plot(tau, th, label=label)
        for i, t in enumerate(tau_D.values()):       # one legend entry for all lock-ups
            ax.axvline(t, lw=0.6, ls=":", color="k", label=r"lock-up, $\tau_D$" if i == 0 else NOLEGEND)
        ax.axhline(math.pi / 2, lw=0.8, color="k", label=r"$\theta = \pi/2$ (locked)")
        ax.set_xlabel(r"$\tau = \omega_p t$")
        ax.set_ylabel(r"$\theta$ [rad]")
        place_legend(ax)
        return fig


def curves_vs_k(title, ylabel, k, curves: dict, band=None, logy=False, hline=None, ylim=None, points=None):
    """One quantity against k for several models; band: the Exudyn spread (reproduce's Band: k, lo,
    hi and the finest's values); points = (k, y, yerr): the reference table's answers with their error bars."""
    with matplotlib.rc_context(STYLE):
        fig, ax = _fig(title)
        if band is not None:
            ax.fill_between(band.k, band.lo, band.hi, color="0.75", alpha=0.7, lw=0,
                            label="exact (Exudyn): spread over discretisations")
            ax.plot(band.k, band.finest, color=COLORS["exudyn"], label=LABELS["exudyn"] + ", finest")
        for name, y in curves.items():
            ax.plot(k, y, color=COLORS.get(name), label=LABELS.get(name, name),
                    ls="--" if name in DASHED else "-")
        if hline is not None:
            ax.axhline(hline[0], lw=0.8, ls=":", color="k", label=hline[1])
        ax.set_xscale("log")
        if logy:
            ax.set_yscale("log")
        if ylim:
            ax.set_ylim(*ylim)
        if points is not None:      # last: the y limits are the data's, not the error bars'
            errorbars_within(ax, *points, label="reference table (converged Exudyn, error bars)", fmt="o", ms=3.5,
                             mfc="white", color="k", capsize=2.5, zorder=5)
        ax.set_xlabel(r"$k = \bar k L / EI$")
        ax.set_ylabel(ylabel)
        place_legend(ax)
        return fig


def fig7(m_R, curves: dict, printed: dict):
    """Rigid-boom tau_D against m_R for several m_T: derived eq (7) solid, printed dashed."""
    with matplotlib.rc_context(STYLE):
        fig, ax = _fig("Fig. 7  Deployment time of rigid booms")
        for (m_T, y), c in zip(curves.items(), matplotlib.colormaps["viridis"](np.linspace(0, 0.9, len(curves)))):
            ax.plot(m_R, y, color=c, label=f"$m_T$ = {m_T:g}")
            if m_T in printed:      # in the legend once, as the black dashed entry below
                ax.plot(m_R, printed[m_T], ls="--", lw=0.9, color=c, label=NOLEGEND)
        ax.plot([], [], "k--", lw=0.9, label="eq (7) as printed (errata E4)")
        ax.axhline(math.pi / 2, lw=0.8, ls=":", color="k", label=r"$\pi/2$ ($m_R\to\infty$)")
        ax.set_xscale("log")
        ax.set_xlabel(r"$m_R = \bar m_R / \bar m_B$")
        ax.set_ylabel(r"$\tau_{Dr}$")
        place_legend(ax)
        return fig


def histories(title, curves: list, ylabel=r"$\theta$ [rad]", hline=(math.pi / 2, r"$\theta = \pi/2$ (lock-up)")):
    """Time histories: curves = [(label, tau, y, style dict)]; hline = (value, label) or None."""
    with matplotlib.rc_context(STYLE):
        fig, ax = _fig(title)
        for label, t, y, style in curves:
            ax.plot(t, y, label=label, **style)
        if hline is not None:
            ax.axhline(hline[0], lw=0.8, color="k", label=hline[1])
        ax.set_xlabel(r"$\tau = \omega_p t$")
        ax.set_ylabel(ylabel)
        place_legend(ax)
        return fig


def threshold_map(m_R, m_T, kstar, title):
    """k* over the (m_R, m_T) grid (m_R may include inf, drawn as the last column)."""
    with matplotlib.rc_context(STYLE):
        fig, ax = _fig(title)
        data = np.log10(np.asarray(kstar, dtype=float))
        im = ax.imshow(data, origin="lower", aspect="auto", cmap="viridis")
        lo, hi = np.nanmin(data), np.nanmax(data)
        ax.set_xticks(range(len(m_R)), [("inf" if math.isinf(x) else f"{x:g}") for x in m_R])
        ax.set_yticks(range(len(m_T)), [f"{x:g}" for x in m_T])
        for i in range(len(m_T)):
            for j in range(len(m_R)):
                v = kstar[i][j]
                bright = np.isfinite(v) and hi > lo and (data[i][j] - lo) / (hi - lo) > 0.6
                ax.text(j, i, "-" if not np.isfinite(v) else f"{v:.3g}", ha="center", va="center",
                        color="k" if bright else "w", fontsize=8)
        ax.grid(False)
        ax.set_xlabel(r"$m_R$")
        ax.set_ylabel(r"$m_T$")
        fig.colorbar(im, ax=ax, label=r"$\log_{10} k^*$")
        return fig
