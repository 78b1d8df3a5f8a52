"""The memo's figures drawn from computed data: pure functions from arrays to matplotlib Figures.

One style for all (``STYLE``); symbols on the axes as in the memo.  Saving is the caller's.
"""
from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..reduced.levels import REGISTRY  # noqa: E402

STYLE = {"figure.figsize": (6.4, 4.2), "font.size": 10, "axes.grid": True, "grid.alpha": 0.3,
         "legend.fontsize": 8.5, "legend.frameon": False, "lines.linewidth": 1.4, "savefig.bbox": "tight",
         "axes.spines.top": False, "axes.spines.right": False}
COLORS = {"exudyn": "k", **{lv.name: lv.color for lv in REGISTRY}}
DASHED = {lv.name for lv in REGISTRY if lv.dashed}   # the memo draws the rigid-deployment curve dashed
LABELS = {"exudyn": "exact (Exudyn ANCF)", **{lv.name: lv.label for lv in REGISTRY}}


def _fig(title=None):
    fig, ax = plt.subplots()
    if title:
        ax.set_title(title, fontsize=10)
    return fig, ax


def fig3(k, omega_1, omega_2, omega_w, w_star):
    """Coupled frequencies of eq (9) against k, with their limits."""
    with plt.rc_context(STYLE):
        fig, ax = _fig("Fig. 3  Nondimensional frequencies, eqs (12)-(13)")
        ax.loglog(k, omega_1, color="tab:blue", label=r"$\omega_1$ (coupled pendulum)")
        ax.loglog(k, omega_2, color="tab:red", label=r"$\omega_2$ (boom flexure)")
        ax.loglog(k, omega_w, ":", color="tab:gray", label=r"$\omega_w=\sqrt{3/(k I_{ww})}$")
        ax.loglog(k, w_star * omega_w, "--", color="tab:red", lw=0.8, label=r"$\omega^*\omega_w$ ($k\to 0$)")
        ax.axhline(w_star, ls="-.", color="tab:red", lw=0.8, label=r"$\omega^*$ ($k\to\infty$)")
        ax.axhline(1.0, ls="-.", color="tab:blue", lw=0.8, label=r"$\omega_\theta = 1$")
        ax.set_xlabel(r"$k = \bar k L / EI$")
        ax.set_ylabel(r"$\omega / \omega_p$")
        ax.legend()
        return fig


def fig4(tau, thetas: dict, tau_D: dict):
    """theta(tau) of eq (10) for two k and the rigid boom."""
    with plt.rc_context(STYLE):
        fig, ax = _fig("Fig. 4  Root rotation during deployment (linear, eq 10)")
        for label, th in thetas.items():
            ax.plot(tau, th, label=label)
        for label, t in tau_D.items():
            ax.axvline(t, lw=0.6, ls=":", color="k")
        ax.axhline(math.pi / 2, lw=0.8, color="k")
        ax.set_xlabel(r"$\tau = \omega_p t$")
        ax.set_ylabel(r"$\theta$ [rad]")
        ax.legend()
        return fig


def curves_vs_k(title, ylabel, k, curves: dict, band=None, logy=False, hline=None, ylim=None, points=None):
    """One quantity against k for several models; band = (k, lo, hi, mid) for the Exudyn spread;
    points = (k, y, yerr) for the reference table's answers with their error bars."""
    with plt.rc_context(STYLE):
        fig, ax = _fig(title)
        if points is not None:
            kp, yp, ep = points
            ax.errorbar(kp, yp, yerr=ep, fmt="o", ms=3.5, mfc="white", color="k", capsize=2.5, zorder=5,
                        label="reference table (converged Exudyn, error bars)")
        if band is not None:
            kb, lo, hi, mid = band
            ax.fill_between(kb, lo, hi, color="0.75", alpha=0.7, lw=0,
                            label="exact (Exudyn): spread over discretisations")
            ax.plot(kb, mid, color=COLORS["exudyn"], label=LABELS["exudyn"] + ", finest")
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
        ax.set_xlabel(r"$k = \bar k L / EI$")
        ax.set_ylabel(ylabel)
        ax.legend()
        return fig


def fig7(m_R, curves: dict, printed: dict):
    """Rigid-boom tau_D against m_R for several m_T: derived eq (7) solid, printed dashed."""
    with plt.rc_context(STYLE):
        fig, ax = _fig("Fig. 7  Deployment time of rigid booms")
        for (m_T, y), c in zip(curves.items(), plt.cm.viridis(np.linspace(0, 0.9, len(curves)))):
            ax.plot(m_R, y, color=c, label=f"$m_T$ = {m_T:g}")
            if m_T in printed:
                ax.plot(m_R, printed[m_T], ls="--", lw=0.9, color=c)
        ax.plot([], [], "k--", lw=0.9, label="eq (7) as printed (errata E4)")
        ax.axhline(math.pi / 2, lw=0.8, ls=":", color="k", label=r"$\pi/2$ ($m_R\to\infty$)")
        ax.set_xscale("log")
        ax.set_xlabel(r"$m_R = \bar m_R / \bar m_B$")
        ax.set_ylabel(r"$\tau_{Dr}$")
        ax.legend()
        return fig


def histories(title, curves: list, ylabel=r"$\theta$ [rad]", hline=math.pi / 2):
    """Time histories: curves = [(label, tau, y, style dict)]."""
    with plt.rc_context(STYLE):
        fig, ax = _fig(title)
        for label, t, y, style in curves:
            ax.plot(t, y, label=label, **style)
        if hline is not None:
            ax.axhline(hline, lw=0.8, color="k")
        ax.set_xlabel(r"$\tau = \omega_p t$")
        ax.set_ylabel(ylabel)
        ax.legend()
        return fig


def threshold_map(m_R, m_T, kstar, title):
    """k* over the (m_R, m_T) grid (m_R may include inf, drawn as the last column)."""
    with plt.rc_context(STYLE):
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
