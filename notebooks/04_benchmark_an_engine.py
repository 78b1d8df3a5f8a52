# %% [markdown]
# # 04 · Benchmarking an engine against the memo
#
# `boomdeploy.compare` treats every solver as an *engine*: something that maps a `Case` to a
# `Deployment` (status, $\tau_D$, $w/L$ at lock-up, the histories, optionally the post-lock-up root
# moment). The built-in engines are the memo's reduced levels and the Exudyn model; a code of your own
# plugs in through `Adapter` (docs/engines.md).
#
# As an example engine we solve the memo's rigid-boom equation on a free hub (eq 7) with scipy's
# `solve_ivp` and an event for $\theta = \pi/2$, in two variants:
#
# * **derived**: eq 7 with the centripetal term $-I_{\theta v}\dot\theta^2\cos\theta$ of the $v$ row,
#   which the memo's $g_1$ contains but its printed eq 7 drops (docs/errata.md, E4);
# * **printed**: eq 7 exactly as printed.
#
# $$\begin{bmatrix} 1 & -I_{\theta v}\sin\theta \\ -I_{\theta v}\sin\theta & I_{vv}\end{bmatrix}
# \begin{Bmatrix}\ddot\theta \\ \ddot v/L\end{Bmatrix}
# + \begin{Bmatrix} 2\zeta\dot\theta + \theta \\ -I_{\theta v}\dot\theta^2\cos\theta\ [\text{derived only}]\end{Bmatrix}
# = \begin{Bmatrix}\pi/2 \\ 0\end{Bmatrix}$$

# %%
import functools
import math
import tempfile

import matplotlib.pyplot as plt
import numpy as np
from scipy.integrate import solve_ivp

from boomdeploy import Case, Deployment, Histories, Status
from boomdeploy.compare import Adapter, compare_case, get_engine, matched, sweep
from boomdeploy.reduced.closed_form import Inertia


def scipy_eq7(case: Case, printed: bool = False) -> Deployment:
    # the rigid boom of eq (7) with scipy; an engine for compare/
    name = "scipy-eq7-printed" if printed else "scipy-eq7"
    I = Inertia.of(case)
    fixed = case.fixed_hub

    def f(tau, y):
        th, v, thd, vd = y
        if fixed:
            return [thd, 0.0, math.pi / 2 - th - 2 * case.zeta * thd, 0.0]
        M = np.array([[1.0, -I.I_tv * math.sin(th)], [-I.I_tv * math.sin(th), I.I_vv]])
        centripetal = 0.0 if printed else -I.I_tv * thd**2 * math.cos(th)
        rhs = np.array([math.pi / 2 - th - 2 * case.zeta * thd, -centripetal])
        acc = np.linalg.solve(M, rhs)
        return [thd, vd, acc[0], acc[1]]

    lock = lambda tau, y: y[0] - math.pi / 2
    lock.terminal, lock.direction = True, 1
    sol = solve_ivp(f, (0.0, 20.0), np.zeros(4), method="DOP853", rtol=1e-10, atol=1e-12,
                    events=lock, dense_output=True)
    if sol.status != 1:
        return Deployment(case, name, Status.NO_LOCKUP if sol.status == 0 else Status.FAILED, sol.message)
    tau_D = float(sol.t_events[0][0])
    th_D, v_D, thd_D, vd_D = sol.y_events[0][0]
    t = np.linspace(0.0, tau_D, 400)
    y = sol.sol(t)
    return Deployment(case, name, Status.LOCKED, "theta reached pi/2", tau_D=tau_D, w_lock=0.0,
                      theta_dot_lock=float(thd_D), v_lock=float(v_D),
                      histories=Histories(tau=t, theta=y[0], v=y[1], w=np.zeros_like(t)))


derived = Adapter(name="scipy-eq7", fn=scipy_eq7, version="1")
printed = Adapter(name="scipy-eq7-printed", fn=functools.partial(scipy_eq7, printed=True), version="1")
print(derived.key)

# %% [markdown]
# The adapter's `key` (name, options, version) is what a sweep's cache files are keyed by: change the
# version whenever your code's results may change.
#
# ## One case: the error table
#
# `compare_case` runs the case on every engine and gives each engine's errors against the *first* one,
# on a common $\tau$ grid up to the earlier lock-up: max and RMS differences of $\theta$, $v/L$, $w/L$ and
# the differences of $\tau_D$ and $w/L$ at lock-up. The reference here is the package's own rigid level;
# `f4` (flexible boom) is there to show how far flexibility moves the answer at $k = 0.1$.

# %%
case = Case(k=0.1, m_T=1.0, m_R=1.0)          # a free hub as heavy as the boom
engines = [get_engine("rigid"), derived, printed, get_engine("f4")]
results, rows = compare_case(case, engines)

cols = ("d_tau_D", "theta_max_abs", "theta_rms", "v_max_abs", "w_max_abs")
print(f"{'engine':>18s} vs {'ref':5s}" + "".join(f"{c:>15s}" for c in cols))
for row in rows:
    print(f"{row.model:>18s} vs {row.against:5s}" + "".join(f"{getattr(row, c):15.2e}" for c in cols))
for r in results:
    print(f"{r.model:>18s}: {r.status.value}, tau_D = {r.tau_D:.6f}, v/L at lock-up = {r.v_lock:.4f}")

# %%
m = matched(results[0], results[2])            # rigid level vs printed eq 7, on one grid
fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 3.8))
for r, style in zip(results[:3], ("-", "--", ":")):
    a1.plot(r.histories.tau, r.histories.v, style, label=r.model)
a1.set_xlabel(r"$\tau$"); a1.set_ylabel("$v/L$ (hub)"); a1.set_title(f"hub motion, {case}", fontsize=9)
a1.legend()
a2.plot(m.tau, m.a["theta"] - m.b["theta"])
a2.set_xlabel(r"$\tau$"); a2.set_ylabel(r"$\theta_\mathrm{rigid} - \theta_\mathrm{printed}$ [rad]")
a2.set_title("what the missing centripetal term changes")
plt.tight_layout()
plt.show()

# %% [markdown]
# Our scipy engine with the derived equation agrees with the package's rigid level to the integration
# tolerance ($10^{-10}$ or so): the benchmark says the engine is right. The printed eq 7 moves the hub
# far too little ($v/L = 0.17$ instead of 0.5 at lock-up: it loses the y momentum the centripetal term
# keeps) and locks up 8.5 % later. Same error table, same code path, whatever engine you plug in.
#
# ## A small sweep: the memo's fig 7
#
# `sweep` runs every engine on every case, writes each finished point to a cache directory (here a
# temporary one, so nothing is written into the repository), and records failures with their reasons
# instead of stopping. Rigid deployment times depend only on the mass ratios (fig 7).

# %%
m_Rs = [0.1, 0.3, 1.0, 3.0, 10.0, 30.0, math.inf]
cases = [Case(k=0.1, m_T=m_T, m_R=m_R) for m_T in (0.0, 1.0) for m_R in m_Rs]
engines = [get_engine("rigid"), derived, printed]
with tempfile.TemporaryDirectory() as cache:
    first = sweep(engines, cases, cache_dir=cache, workers=1, progress=False)
    again = sweep(engines, cases, cache_dir=cache, workers=1, progress=False)
print(f"{len(first.rows)} points, computed {first.computed}; the second call computed {again.computed}"
      f" (read from the cache); failures: {len(first.failures)}")

table = {}
for row in first.rows:
    table[(row["model"], row["m_T"], float(row["m_R"]))] = row["tau_D"]
fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 3.8))
x = np.array([m if math.isfinite(m) else 1e3 for m in m_Rs])
for m_T, col in ((0.0, "C0"), (1.0, "C1")):
    ref = np.array([table[("rigid", m_T, m)] for m in m_Rs])
    for model, style in (("rigid", "-"), ("scipy-eq7", "o"), ("scipy-eq7-printed", "--")):
        y = np.array([table[(model, m_T, m)] for m in m_Rs])
        a1.semilogx(x, y, style, color=col, label=f"{model}, $m_T$ = {m_T:g}")
        if model != "rigid":
            a2.semilogx(x, 100 * (y - ref) / ref, style, color=col, label=f"{model}, $m_T$ = {m_T:g}")
a1.set_xlabel(r"$m_R$ (the last point is $m_R = \infty$)"); a1.set_ylabel(r"rigid $\tau_D$")
a2.set_xlabel(r"$m_R$"); a2.set_ylabel(r"$\tau_D$ error against the rigid level [%]")
a1.legend(fontsize=7); a2.legend(fontsize=7)
plt.tight_layout()
plt.show()

# %% [markdown]
# The printed eq 7 overestimates the rigid deployment time by up to 14 % for a light hub, and the error
# vanishes as $m_R \to \infty$, where the $v$ row is struck (docs/errata.md, E4). To benchmark your own
# multibody code, replace `scipy_eq7` by a function that runs your code on a `Case` (with
# `SIBoom.from_case` if it works in SI units) and fills a `Deployment`; the rest of this notebook stays
# the same. For process pools (`workers > 1`) the function must live in an importable module, so that
# it can be pickled.
