"""History plots of a certification: a leaf the package never imports by itself.  Plain
``matplotlib.figure.Figure`` objects (no pyplot), so no backend is chosen and none needs closing."""
from __future__ import annotations

from matplotlib.figure import Figure


def history_figure(ref, result):
    """theta, v/L and w/L of one engine result beside the reference histories."""
    fig = Figure(figsize=(11, 3.2))
    axes = fig.subplots(1, 3)
    for ax, name, label in zip(axes, ("theta", "v", "w"), (r"$\theta$ [rad]", "$v/L$", "$w/L$")):
        if ref.histories is not None:
            ax.plot(ref.histories.tau, getattr(ref.histories, name), "k-", lw=2.2, alpha=0.45, label="reference")
        if result.histories is not None:
            ax.plot(result.histories.tau, getattr(result.histories, name), "r--", lw=1.1, label=result.model)
        ax.set_xlabel(r"$\tau$")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, frameon=False)
    fig.suptitle(f"{ref.name}{' (fragile)' if ref.fragile else ''}: k = {ref.case.k:g}, m_T = {ref.case.m_T:g}, "
                 f"m_R = {ref.case.as_dict()['m_R']}, zeta = {ref.case.zeta:g}; {result.status.value}", fontsize=9)
    fig.tight_layout()
    return fig


def save(fig, path) -> None:
    fig.savefig(path, dpi=90)
