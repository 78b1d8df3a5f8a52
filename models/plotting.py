"""Plots of a scenario's outputs (models.outputs.ScenarioResult): histories, shapes and an
animation of hub and booms.  A leaf: the package never imports it, and it sets no backend.

    from boomdeploy.models.outputs import simulate_scenario
    from boomdeploy.models import plotting
    r = simulate_scenario(sc, shapes_at=np.linspace(0, sc.end.time, 101))
    plotting.histories(r, ["theta[0]", "w[0]"]); plotting.shapes(r)
    plotting.animate(r).save("run.gif", writer="pillow")
"""
from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation


def histories(result, names, ax=None, nondimensional: bool = False):
    """Each output in ``names`` (a list of names, or one name) against time, the lock-ups
    marked; returns the Axes."""
    names = [names] if isinstance(names, str) else list(names)
    if ax is None:
        ax = plt.figure().add_subplot()
    cols = result.columns(nondimensional)
    for name in names:
        if name not in cols:
            raise KeyError(f"no output {name!r}; there are {', '.join(n for n in cols if n not in ('t', 'stage'))}")
        ax.plot(cols["t"], cols[name], label=name)
    k = result.scenario.scales.time if nondimensional else 1.0
    for x in result.lockups:
        ax.axvline(x.time / k, color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("t / time scale" if nondimensional else "t")
    ax.set_ylabel(names[0] if len(names) == 1 else ", ".join(names))
    ax.legend()
    return ax


def shapes(result, ax=None):
    """The booms' shapes at the instants the run kept (``shapes_at``), darker later."""
    if not result.shapes:
        raise ValueError("the result has no shapes: run simulate_scenario(..., shapes_at=[...])")
    if ax is None:
        ax = plt.figure().add_subplot()
    times = sorted({s.t for s in result.shapes})
    for s in result.shapes:
        shade = 0.85 * (1 - times.index(s.t) / max(1, len(times) - 1))
        ax.plot(s.x, s.y, color=(shade, shade, shade + 0.15 * (1 - shade)), lw=1)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    return ax


def animate(result, interval: float = 50.0):
    """A matplotlib FuncAnimation of hub (a cross that turns with it) and booms over the kept
    shapes; save it with ``.save("run.gif", writer="pillow")`` or ``writer="ffmpeg"`` (MP4)."""
    if not result.shapes:
        raise ValueError("the result has no shapes: run simulate_scenario(..., shapes_at=[...])")
    times = sorted({s.t for s in result.shapes})
    frames = {t: [s for s in result.shapes if s.t == t] for t in times}
    fig, ax = plt.subplots()
    xs = np.concatenate([s.x for s in result.shapes])
    ys = np.concatenate([s.y for s in result.shapes])
    pad = 0.1 * max(np.ptp(xs), np.ptp(ys), 1e-9)
    ax.set_xlim(xs.min() - pad, xs.max() + pad)
    ax.set_ylim(ys.min() - pad, ys.max() + pad)
    ax.set_aspect("equal")
    size = 0.05 * max(np.ptp(xs), np.ptp(ys), 1e-9)
    lines = [ax.plot([], [], lw=2)[0] for _ in frames[times[0]]]
    hub, = ax.plot([], [], "k-", lw=3)
    label = ax.text(0.02, 0.95, "", transform=ax.transAxes)
    hx, hy, ha = (np.interp(times, result.t, result.series[n]) for n in ("hub_x", "hub_y", "hub_angle"))

    def draw(k):
        for line, s in zip(lines, frames[times[k]]):
            line.set_data(s.x, s.y)
        c, s_ = math.cos(ha[k]) * size, math.sin(ha[k]) * size
        hub.set_data([hx[k] - c, hx[k] + c, np.nan, hx[k] + s_, hx[k] - s_],
                     [hy[k] - s_, hy[k] + s_, np.nan, hy[k] - c, hy[k] + c])
        label.set_text(f"t = {times[k]:.3g}")
        return (*lines, hub, label)

    return FuncAnimation(fig, draw, frames=len(times), interval=interval, blit=True)
