# %% [markdown]
# # 05 · Explore the parameters with sliders
#
# The memo's answer depends on the stiffness parameter $k = \bar k L / EI$, the tip-mass ratio
# $m_T$ and the root damping ratio $\zeta$ (and on $m_R$; here the hub is fixed, $m_R = \infty$).
# This notebook puts three sliders on the reduced model (`boomdeploy.reduced.deploy`) so that you
# can watch what each one does to the deployment: the rotation $\theta(\tau)$ against the rigid
# boom's, and the tip deflection $w/L$ up to lock-up at $\theta = \pi/2$.
#
# Each slider position deploys the consistent level `f4` and the `linear` level of the memo (a
# fraction of a second each). Things to try:
#
# * move $k$ from 0.01 to 100 with $\zeta = 0$: below $k \approx 1$ the boom deploys like a rigid
#   one ($\tau_D \approx \pi/2$); above it the tip lags, $|w/L|$ at lock-up grows and $\tau_D$ falls
#   (the threshold of the memo's figs 5 and 6);
# * at $k = 1$, raise $m_T$: a heavier tip bends the boom more;
# * at $k = 0.16$, set $\zeta = 0.02$: the ripple of the flexible modes is damped (the memo's fig 8).

# %%
import math

import ipywidgets as widgets
import matplotlib.pyplot as plt
import numpy as np
from IPython.display import display

from boomdeploy import Case
from boomdeploy.reduced import deploy
from boomdeploy.reduced.closed_form import rigid_theta


def explore(k=1.0, m_T=1.0, zeta=0.0):
    """Deploy one case on the levels f4 and linear, plot theta and w/L, print the lock-up state;
    returns the f4 result (the slider widget keeps it as its ``result``)."""
    case = Case(k=k, m_T=m_T, zeta=zeta)
    runs = {level: deploy(case, level) for level in ("f4", "linear")}
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 3.8))
    tau = np.linspace(0, 2.2, 400)
    a1.plot(tau, rigid_theta(tau, zeta), color="0.6", ls="--", label="rigid boom")
    for level, r in runs.items():
        h = r.histories
        a1.plot(h.tau, h.theta, label=level)
        a2.plot(h.tau, h.w, label=level)
        print(f"{level:>6}: {r.status.value}, tau_D = {r.tau_D:.4f}, w/L at lock-up = {r.w_lock:+.4f}"
              if r.locked else f"{level:>6}: {r.status.value} ({r.reason})")
    a1.axhline(math.pi / 2, color="k", lw=0.7)
    a1.set_xlabel(r"$\tau$"); a1.set_ylabel(r"$\theta$ [rad]"); a1.set_title("root rotation")
    a2.axhline(0, color="k", lw=0.7)
    a2.set_xlabel(r"$\tau$"); a2.set_ylabel(r"$w/L$"); a2.set_title("tip deflection")
    a1.legend(); a2.legend()
    fig.suptitle(f"k = {k:.3g}, m_T = {m_T:.3g}, zeta = {zeta:.3g}, fixed hub")
    plt.show()
    return runs["f4"]


# %% [markdown]
# One case without sliders first (this is what a static page of the notebook shows): $k = 1$, near
# the threshold.

# %%
explore(k=1.0)

# %% [markdown]
# ## The sliders
#
# $k$ moves on a log scale from $10^{-2}$ to $10^2$; $m_T$ from 0 to 4; $\zeta$ from 0 to 0.2. In
# Jupyter, each change redraws the figure (a static web page cannot run Python: there only the
# controls are listed).

# %%
explorer = widgets.interactive(
    explore,
    k=widgets.FloatLogSlider(value=1.0, base=10, min=-2, max=2, step=0.05, description="k",
                             continuous_update=False),
    m_T=widgets.FloatSlider(value=1.0, min=0.0, max=4.0, step=0.25, description="m_T", continuous_update=False),
    zeta=widgets.FloatSlider(value=0.0, min=0.0, max=0.2, step=0.01, description="zeta",
                             continuous_update=False),
)
display(explorer)

# %% [markdown]
# ## Moving the sliders from code
#
# The sliders are ordinary Python objects: setting a value runs the callback, exactly as dragging
# it does. This is how the notebook is checked without a browser, and a way to script a small
# tour. Each line below moves one slider and reads the f4 result the callback returned.

# %%
k_slider, m_T_slider, zeta_slider = explorer.children[:3]
tour = []
for slider, value in ((k_slider, 10.0), (m_T_slider, 2.0), (zeta_slider, 0.05)):
    slider.value = value
    r = explorer.result
    tour.append((r.case.k, r.case.m_T, r.case.zeta, r.tau_D, r.w_lock))
    print(f"after {slider.description} = {value:g}: f4 case k = {r.case.k:.3g}, m_T = {r.case.m_T:.3g}, "
          f"zeta = {r.case.zeta:.3g}: tau_D = {r.tau_D:.6f}, w_lock = {r.w_lock:+.6f}")

# %% [markdown]
# Past the threshold ($k = 10$) the tip lags far behind the root and the boom reaches $\pi/2$ well
# before the rigid $\tau_D = \pi/2$; a heavier tip deflects more; damping slows the deployment.
