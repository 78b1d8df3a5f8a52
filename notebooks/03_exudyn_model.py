# %% [markdown]
# # 03 · The Exudyn model: building, running, converging, and boom shapes
#
# The memo took its "exact" answers from a finite-element deployment code. `boomdeploy.models` plays
# that part with the multibody library Exudyn: one boom is `n_el` ANCF cable elements (large rotations
# and deflections, nearly inextensible), with a point mass at the tip, a pin to the hub, the preloaded
# root spring-damper $T = \bar k(\pi/2 - \theta) - c\dot\theta$, and a latch that locks the root at
# $\theta = \pi/2$ (a perfectly plastic impact). Units are scaled so that $L = EI = 1$ and $\omega_p = 1$:
# Exudyn's time *is* $\tau$ (docs/models.md).
#
# We use $k = 1$, near the memo's threshold, where the boom bends visibly, and 2 % root damping, which
# makes the results converge tightly with the mesh (without damping the first passage of an oscillating
# $\theta$ through $\pi/2$ is sensitive to the discretisation).

# %%
import math

import exudyn as exu
import matplotlib.pyplot as plt
import numpy as np
from exudyn.itemInterface import SensorNode

from boomdeploy import Case
from boomdeploy import models
from boomdeploy.reduced import deploy as reduced_deploy

case = Case(k=1.0, m_T=1.0, zeta=0.02)      # fixed hub (m_R = inf)
d = models.deploy(case, n_el=8, dtau=1e-3, post_lock_periods=1.5)
print(d.status.value, "-", d.reason)
print(f"tau_D = {d.tau_D:.5f}, w/L at lock-up = {d.w_lock:.5f}, peak M_R/(EI/L) = {d.post_lock.M_R_peak:.4f}")
print(f"wall time {d.info['wall_time_s']:.2f} s, kinetic energy lost in the latch "
      f"{d.info['latch_energy_lost'] / d.info['kinetic_energy_lock']:.1e} of the total")

# %% [markdown]
# ## A small convergence look
#
# Refine the mesh ($n_{el}$ = 4, 8, 16 elements) at the fixed step $\Delta\tau = 10^{-3}$ and compare
# with the memo's reduced equations (level `f4`, one cubic shape).

# %%
runs = {n: models.deploy(case, n_el=n, dtau=1e-3, post_lock_periods=1.5) for n in (4, 8, 16)}
f4 = reduced_deploy(case, "f4", post_lock_periods=1.5)

print(f"{'model':>10s} {'tau_D':>10s} {'w_lock':>10s} {'M_R peak':>10s}")
for n, r in runs.items():
    print(f"{'n_el=' + str(n):>10s} {r.tau_D:10.6f} {r.w_lock:10.6f} {r.post_lock.M_R_peak:10.4f}")
print(f"{'f4':>10s} {f4.tau_D:10.6f} {f4.w_lock:10.6f} {f4.post_lock.M_R_peak:10.4f}")
ref = runs[16]
for n in (4, 8):
    print(f"n_el={n} vs 16: d tau_D = {runs[n].tau_D - ref.tau_D:+.1e}, d w_lock = {runs[n].w_lock - ref.w_lock:+.1e}")

# %%
fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(13, 3.8))
for n, r in runs.items():
    a1.plot(r.histories.tau, r.histories.theta, label=f"Exudyn, n_el = {n}")
    a2.plot(r.histories.tau, r.histories.w, label=f"n_el = {n}")
    a3.plot(r.post_lock.tau, r.post_lock.M_R, label=f"n_el = {n}")
a1.plot(f4.histories.tau, f4.histories.theta, "k--", lw=1, label="reduced f4")
a2.plot(f4.histories.tau, f4.histories.w, "k--", lw=1, label="reduced f4")
a3.plot(f4.post_lock.tau, f4.post_lock.M_R, "k--", lw=1, label="reduced f4 + modes")
a1.axhline(math.pi / 2, color="grey", lw=0.6)
a1.set_xlabel(r"$\tau$"); a1.set_ylabel(r"$\theta$ [rad]"); a1.set_title("root rotation")
a2.set_xlabel(r"$\tau$"); a2.set_ylabel(r"$w/L$"); a2.set_title("tip deflection, deployment")
a3.set_xlabel(r"$\tau$"); a3.set_ylabel(r"$M_R \,/\, (EI/L)$"); a3.set_title("root moment after lock-up")
a1.legend(fontsize=8)
plt.tight_layout()
plt.show()

# %% [markdown]
# Between 8 and 16 elements $\tau_D$ and $w/L$ at lock-up change by less than $10^{-4}$; the root moment
# after lock-up converges more slowly, because it is a curvature (a second derivative of the shape)
# and the latch's sudden stop excites many modes.
#
# The reduced `f4` equations are *not* close here. At $k = 1$, on the memo's threshold, the tip deflects
# by half the boom length during deployment, and one cubic shape with its single bending frequency
# cannot follow the Exudyn boom (its oscillations of $\theta$ and $w$ run ahead). Below the threshold
# they are close ($\tau_D$ to 0.1 %, $w/L$ to $2\cdot10^{-3}$); at $k = 0.1$ with the same damping:

# %%
small = Case(k=0.1, m_T=1.0, zeta=0.02)
e, r = models.deploy(small, n_el=8, dtau=1e-3), reduced_deploy(small, "f4")
print(f"k = 0.1: Exudyn tau_D = {e.tau_D:.5f}, w/L = {e.w_lock:+.5f};   "
      f"f4 tau_D = {r.tau_D:.5f}, w/L = {r.w_lock:+.5f}")


# %% [markdown]
# ## Boom shapes during deployment and after lock-up
#
# `deploy` returns only the tip's history. To see the whole boom we use the builder API
# (`spec` → `build_model` → `simulate`) and add our own Exudyn sensors on every node before running.
# The sensors record the *last* solver run of `simulate`, so we run twice: once stopped just before
# lock-up (`tau_max` below $\tau_D$: status `no-lockup`), and once through lock-up into the
# post-lock-up vibration.

# %%
def run_with_node_sensors(tau_max, post_lock_periods):
    model = models.build_model(models.spec(case, n_el=8))
    sensors = [model.mbs.AddSensor(SensorNode(nodeNumber=node, storeInternal=True, writeToFile=False,
                                              outputVariableType=exu.OutputVariableType.Position))
               for node in model.boom.nodes]
    model.mbs.Assemble()
    result = models.simulate(model, case, dtau=1e-3, tau_max=tau_max, post_lock_periods=post_lock_periods)
    data = np.array([model.mbs.GetSensorStoredData(sn) for sn in sensors])   # (node, step, [t, x, y, z])
    return result, data

tau_D = runs[8].tau_D
before, dep = run_with_node_sensors(tau_max=math.floor(tau_D / 1e-3) * 1e-3, post_lock_periods=None)
after, post = run_with_node_sensors(tau_max=10.0, post_lock_periods=1.0)
print(before.status.value, "| deployment samples:", dep.shape[1], "| post-lock samples:", post.shape[1])

def snapshot(data, t):
    i = np.argmin(np.abs(data[0, :, 0] - t))
    return data[0, i, 0], data[:, i, 1], data[:, i, 2]

def root_frame(x, y, th):
    # along the root tangent e1 = (sin th, cos th) and across it, e2 = (-cos th, sin th)
    return np.sin(th) * x + np.cos(th) * y, -np.cos(th) * x + np.sin(th) * y


# %%
t_dep = np.linspace(0.0, dep[0, -1, 0], 6)[1:]
t_post = after.tau_D + np.linspace(0.0, 1.0, 5)[1:] * (post[0, -1, 0] - after.tau_D)
fig, axes = plt.subplots(1, len(t_dep) + len(t_post), figsize=(15, 2.8), sharey=True)
for ax, t in zip(axes, list(t_dep) + list(t_post)):
    src = dep if t <= dep[0, -1, 0] else post
    tt, x, y = snapshot(src, t)
    ax.plot([0, 1], [0, 0], color="lightgrey", lw=4)          # where the boom locks
    ax.plot(x, y, "o-", ms=3, color="C0" if src is dep else "C3")
    ax.plot(x[-1], y[-1], "ks", ms=6)                           # tip mass
    ax.set_title(("deploy" if src is dep else "locked") + f"\n$\\tau$ = {tt:.2f}", fontsize=9)
    ax.set_aspect("equal"); ax.set_xlim(-0.2, 1.2); ax.set_ylim(-0.7, 1.1)
    ax.set_xlabel("$x/L$")
axes[0].set_ylabel("$y/L$")
plt.show()

# %%
fig, ax = plt.subplots(figsize=(7, 4))
h = before.histories
cmap_dep, cmap_post = plt.get_cmap("Blues"), plt.get_cmap("Reds")
for j, t in enumerate(np.linspace(0.2, dep[0, -1, 0], 7)):
    tt, x, y = snapshot(dep, t)
    s, W = root_frame(x, y, np.interp(tt, h.tau, h.theta))
    ax.plot(s, W, color=cmap_dep(0.3 + 0.7 * j / 6), label=f"deploy, $\\tau$ = {tt:.2f}")
for j, t in enumerate(after.tau_D + np.linspace(0.05, 0.6, 4)):
    tt, x, y = snapshot(post, t)
    s, W = root_frame(x, y, math.pi / 2)
    ax.plot(s, W, "--", color=cmap_post(0.4 + 0.6 * j / 3), label=f"locked, $\\tau$ = {tt:.2f}")
ax.axhline(0, color="k", lw=0.6)
ax.set_xlabel("distance along the root tangent / $L$")
ax.set_ylabel("deflection across the root tangent, $W/L$")
ax.legend(fontsize=7, ncol=2)
plt.show()

# %% [markdown]
# In the root frame the deflection is the memo's $W(s)$, positive *against* the direction of rotation
# (eq A4). During deployment $W > 0$: the boom and its tip mass lag behind the root, which the spring
# drives, most strongly just after the start, when the full preload hits the root. At lock-up the root
# stops dead, the tip mass keeps moving, and the boom swings ahead of the locked line ($W < 0$) and
# vibrates about it like a clamped beam with a tip mass: that vibration makes the root bending moment
# of the memo's fig 9.
