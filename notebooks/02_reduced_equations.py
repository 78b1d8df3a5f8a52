# %% [markdown]
# # 02 · The reduced equations and why a consistent set of nonlinear terms matters
#
# The memo describes a boom by three degrees of freedom, $d = (\theta, v/L, w/L)$: root rotation, hub
# motion, and tip deflection of the cubic shape $W(s) = w\,s^2(3-s)/2$. With the axial shortening
# $u/L = -(3/5)(w/L)^2$ of an inextensible boom, its equations of motion (eq 3) are
#
# $$M(\theta)\,\ddot d + D\,\dot d + K\,d + \sum_{i=1}^{4} g_i = F,\qquad
# K = \mathrm{diag}(1, 0, 3/k),\quad F = (\pi/2, 0, 0),$$
#
# dots being derivatives in $\tau$. The memo compares *levels* of nonlinear terms,
# $f_j = g_1 + \dots + g_j$:
#
# | level | keeps | memo's words |
# |---|---|---|
# | `linear` | no $g_i$ | linear kinematics, linear structure |
# | `f1` | $g_1$: terms linear in the deflection | approximate nonlinear kinematics |
# | `f2` | $g_1 + g_2$ | exact nonlinear kinematics, linear structure |
# | `f3` | $f_2$ + differential stiffness $(6/5)(w/L)\dot\theta^2$ | ... with differential stiffness |
# | `f4` | $f_3$ + all first-order structural terms | the consistent set |
#
# `boomdeploy.reduced.derivation` derives all of them with sympy from the memo's assumptions (a
# Lagrangian: kinetic energy of boom, tip and hub, spring and bending energy). This takes a few seconds.

# %%
import math

import matplotlib.pyplot as plt
import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp

from boomdeploy import Case
from boomdeploy.reduced import deploy
from boomdeploy.reduced import derivation as D
from boomdeploy.reduced.closed_form import Inertia
from boomdeploy.reduced.solve import rhs

sp.init_printing()
g = D.g_vectors()                   # (g_1, g_2, g_3, g_4), each a 3-vector (theta, v, w rows)
theta, V, q = D.DOF                 # theta(tau), v/L, w/L
tau = D.tau

# %% [markdown]
# ## The g vectors
#
# The derivation gives the $g_i$ with the inertia coefficients written out in $m_T$ and $m_R$. To read
# them as the memo prints them (eqs 4b-4d) we write the memo's form with the symbols $I_{ww}, I_{v w},
# I_{\theta v}$ and check that the difference is zero once the symbols are replaced by their
# definitions ($I_{ww} = H_2/H_1$, ...).

# %%
Iww, Ivw, Itv = sp.symbols(r"I_ww I_vw I_\theta\ v")
d1, d2 = (lambda f: sp.diff(f, tau)), (lambda f: sp.diff(f, tau, 2))
c, s = sp.cos(theta), sp.sin(theta)
memo = [
    sp.Matrix([Ivw * q * d2(V) * c,
               Ivw * (d2(theta) * q * c - d1(theta)**2 * q * s + 2 * d1(theta) * d1(q) * c)
               - Itv * d1(theta)**2 * c,
               -Iww * q * d1(theta)**2]),                                           # eq (4b)
    sp.Matrix([Iww * (q**2 * d2(theta) + 2 * q * d1(q) * d1(theta)), 0, 0]),       # eq (4c)
    sp.Matrix([0, 0, sp.Rational(6, 5) * q * d1(theta)**2]),                        # eq (4d)
]
values = {Iww: D.I_ww, Ivw: D.I_vw, Itv: D.I_tv}
for i in range(3):
    print(f"g_{i + 1} derived - memo:", sp.simplify(g[i] - memo[i].subs(values)).T)

# shorter symbols for display
dots = {d2(theta): sp.Symbol(r"\ddot\theta"), d1(theta): sp.Symbol(r"\dot\theta"),
        d2(q): sp.Symbol(r"\ddot w"), d1(q): sp.Symbol(r"\dot w"), d2(V): sp.Symbol(r"\ddot v")}
plain = {theta: sp.Symbol(r"\theta"), q: sp.Symbol("w"), V: sp.Symbol("v")}
show = lambda e: e.subs(dots).subs(plain)
show(memo[0]), show(memo[1]), show(memo[2])

# %% [markdown]
# ($w$ and $v$ stand for $w/L$ and $v/L$.) The fourth vector, $g_4$, holds what the inextensibility
# constraint adds: many more terms. The memo prints it as (A10); the derivation agrees with every term
# but one bracket (docs/errata.md, E3):

# %%
print("number of terms in the rows of g_4:", [len(sp.Add.make_args(sp.expand(x))) for x in g[3]])
diff = sp.simplify(D.printed_g4() - g[3])
show(diff)

# %% [markdown]
# ## Deployment time and tip deflection against k
#
# Now the numbers. For $m_T = 1$ and a fixed hub (the memo's figs 5 and 6) we deploy each level over
# $10^{-2} \le k \le 10^2$ and record $\tau_D$ (the first $\tau$ with $\theta = \pi/2$) and $w/L$ at
# that instant. A level that blows up before lock-up gives no point (status `failed`).

# %%
ks = np.logspace(-2, 2, 41)
levels = ("linear", "f1", "f2", "f3", "f4")
runs = {lev: [deploy(Case(k=k), lev) for k in ks] for lev in levels}

fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
for lev in levels:
    tD = np.array([r.tau_D if r.locked else np.nan for r in runs[lev]])
    wL = np.array([r.w_lock if r.locked else np.nan for r in runs[lev]])
    a1.semilogx(ks, tD, ".-", label=lev)
    a2.loglog(ks, np.abs(wL), ".-", label=lev)
a1.axhline(math.pi / 2, color="k", lw=0.8, ls="--", label=r"rigid, $\pi/2$")
a1.set_xlabel("$k$"); a1.set_ylabel(r"$\tau_D$"); a1.set_title("deployment time")
a2.set_xlabel("$k$"); a2.set_ylabel(r"$|w/L|$ at lock-up"); a2.set_title("tip deflection at lock-up")
a1.legend(); a2.legend()
plt.show()
print("f1 fails from k =", ks[[not r.locked for r in runs["f1"]].index(True)].round(3), ":",
      next(r.reason for r in runs["f1"] if not r.locked))

# %% [markdown]
# The memo's conclusions are visible: below $k \approx 1$ every consistent level stays close to the
# rigid $\tau_D = \pi/2$; `linear` and `f4` show the threshold near $k = 1$ and the fall of $\tau_D$ above
# it. `f1` (kinematic terms linear in the deflection) blows up already at small $k$ (the memo puts its
# threshold at $k = 0.02$; here it still locks up to $k \approx 0.05$), and `f2` and `f3` give deployment
# times that rise instead of fall above the threshold. The `f1` blow-up happens in finite time: solving
# its two rows for $\ddot\theta$ gives the term
# $I_{\theta w} I_{ww}\,(w/L)\,\dot\theta^2 / (I_{ww} - I_{\theta w}^2)$, and
# $I_{ww} - I_{\theta w}^2 = 0.013$ for $m_T = 1$, so once $w > 0$ the rotation rate feeds itself,
# $\ddot\theta \approx 69\,(w/L)\,\dot\theta^2$.
#
# ## Spin softening against centrifugal stiffening
#
# Why does keeping *some* nonlinear terms do harm? Look at the $w$ row. Its terms proportional to
# $(w/L)\dot\theta^2$ are $-I_{ww}(w/L)\dot\theta^2$ from $g_1$ (the boom's own inertia thrown outward
# in the rotating frame: *spin softening*) and $+(6/5)(w/L)\dot\theta^2$ from $g_3$ (the centrifugal
# tension along the boom stiffens it). The effective bending stiffness of the $w$ row is
#
# $$K_\text{eff} = \frac{3}{k} - \left(I_{ww} - \tfrac{6}{5}\,[\text{level} \ge f_3]\right)\dot\theta^2 .$$
#
# Let sympy read the coefficient off the derived equations:

# %%
fixed = lambda rows: D.fix_hub(rows)
for lev in ("f1", "f2", "f3", "f4"):
    row = sp.expand(fixed(D.residual(lev))[2])
    coeff = sp.simplify(row.coeff(q).coeff(d1(theta), 2).subs({theta: 0}))
    print(f"{lev}: coefficient of (w/L) theta'^2 in the w row =", coeff,
          f"= {float(coeff.subs(D.m_T, 1)):+.4f} for m_T = 1")

# %% [markdown]
# (For `f4` the constraint terms add more, with higher powers of $w$; the linear coefficient is that
# of `f3`.) For $m_T = 1$, $I_{ww} = 0.927 < 6/5$: with the differential stiffness the net effect is
# *stiffening*. Without it, along the rigid deployment $\dot\theta = (\pi/2)\sin\tau$, the stiffness
# drops and vanishes when $\dot\theta^2 = 3/(k I_{ww})$, first at lock-up for
# $k = 3/(I_{ww}(\pi/2)^2) \approx 1.3$: the boom would buckle outward.

# %%
I_ww = Inertia.of(Case(k=1.0)).I_ww
t = np.linspace(0, math.pi / 2, 200)
thd = (math.pi / 2) * np.sin(t)
fig, ax = plt.subplots(figsize=(6, 3.8))
for k, col in ((0.3, "C0"), (1.0, "C1"), (2.0, "C3")):
    ax.plot(t, 1 - (k / 3) * I_ww * thd**2, color=col, label=f"f1, f2: k = {k}")
    ax.plot(t, 1 - (k / 3) * (I_ww - 1.2) * thd**2, color=col, ls="--", label=f"f3, f4: k = {k}")
ax.axhline(0, color="k", lw=0.8)
ax.set_xlabel(r"$\tau$ (rigid deployment, $\dot\theta = (\pi/2)\sin\tau$)")
ax.set_ylabel(r"$K_\mathrm{eff} \,/\, (3/k)$")
ax.legend(ncol=2, fontsize=8)
plt.show()
print(f"k at which f1/f2 lose all bending stiffness at lock-up: {3 / (I_ww * (math.pi / 2)**2):.3f}")


# %% [markdown]
# ## Energy: which levels come from a Lagrangian?
#
# Without damping the exact system conserves its energy (kinetic + spring + bending). `f2` (the
# Lagrangian with $u = 0$) and `f4` (with $u = -(3/5)w^2$) conserve their energies to round-off.
# `f1` keeps $-I_{ww} w\dot\theta^2$ in the $w$ row but drops its partner in the $\theta$ row (in $g_2$);
# `f3` adds the differential stiffness to the $w$ row without the matching $\theta$-row terms (in $g_4$).
# Their energies drift: the equations pump energy in or out. We integrate each level from rest with
# scipy (the plain right-hand side `reduced.solve.rhs`) and watch the energy of its parent Lagrangian.

# %%
def energy(level, k):
    # the energy as a numpy function of (theta, v, w, theta', v', w'), fixed hub, m_T = 1
    return D.numeric(D.energy(level, True), {D.k: k, D.m_T: 1.0})

show(sp.trigsimp(D.energy("f2", True)).subs(D.m_T, 1))

# %%
fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
for ax, k in zip(axes, (0.03, 0.5)):
    for lev, parent in (("f1", "f2"), ("f2", "f2"), ("f3", "f4"), ("f4", "f4")):
        sol = solve_ivp(rhs(lev, Case(k=k)), (0, 1.6), np.zeros(6), method="DOP853",
                        rtol=1e-10, atol=1e-12, dense_output=True)
        tt = np.linspace(0, sol.t[-1], 300)
        e = energy(parent, k)(*sol.sol(tt))
        drift = np.abs(e - e[0]) / abs(e[0])
        ax.semilogy(tt, np.maximum(drift, 1e-16), label=f"{lev} (energy of {parent})"
                    + ("" if sol.status == 0 else ": blew up"))
    ax.set_title(f"k = {k}")
    ax.set_xlabel(r"$\tau$")
    ax.set_ylim(1e-16, 1e2)
    ax.legend(fontsize=8)
axes[0].set_ylabel(r"$|E(\tau) - E(0)| \,/\, E(0)$")
plt.show()

# %% [markdown]
# `f2` and `f4` stay at round-off ($10^{-11}$ and below); `f1` and `f3` drift by percents, and at
# $k = 0.5$ `f1` does not even survive the deployment. This is the memo's lesson in one picture: a
# consistent set of nonlinear terms is one that comes from one energy, and $f_4$ is that set here.
#
# (That `f2` conserves energy and still gives poor answers above the threshold is the other half of the
# lesson: consistent is necessary, but $f_2$ neglects the axial shortening of the boom, so its
# $K_\text{eff}$ has no centrifugal stiffening.)
