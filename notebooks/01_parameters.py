# %% [markdown]
# # 01 · The deploying booms and their nondimensional parameters
#
# NASA TM-87617 (McGowan & Housner, 1985) studies two flexible booms that carry tip masses and sit on a
# central hub. A preloaded rotational spring at each root swings the booms out through 90 degrees;
# there the root joint locks rigid and the booms vibrate. The root moment during deployment is
#
# $$T = \bar k\,(\pi/2 - \theta) - c\,\dot\theta ,$$
#
# with $\bar k$ the spring constant [N m/rad] and $c$ a viscous damper [N m s/rad].
#
# The memo shows that, once everything is made dimensionless, the answer depends on only three
# numbers, plus the damping ratio:
#
# | symbol | definition | meaning |
# |---|---|---|
# | $k$ | $\bar k L / EI$ | root spring stiffness over boom bending stiffness |
# | $m_T$ | $\bar m_T / \bar m_B$ | tip mass over boom mass |
# | $m_R$ | $\bar m_R / \bar m_B$ | *half* the hub mass over boom mass ($\infty$: the hub does not move) |
# | $\zeta$ | $c / (2\sqrt{\bar k J})$, $J = (\bar m_T + \bar m_B/3) L^2$ | damping ratio of the rigid pendulum mode |
# | $\tau$ | $\omega_p t$, $\omega_p^2 = \bar k / J$ | time in units of the rigid pendulum frequency |
#
# In this notebook we start from the SI data of a real arm, go to these numbers with
# `boomdeploy.SIBoom`, and come back to seconds and newton metres.

# %% [markdown]
# ## The memo's example: the Space Shuttle arm
#
# The memo says: *"if a rotational spring constant were sized to rotate the upper and lower arm booms of
# the Space Shuttle RMS through a 90 degree rotation in 15 seconds while carrying a 32,000 pound
# payload, the value of k would be 0.10"*. The memo does not print the arm data it used (they are in its
# reference 11), so we use public, approximate data and say which are estimates:
#
# * arm length about 15.2 m (50 ft) and arm mass about 410 kg (905 lb): the figures NASA and the
#   Canadian Space Agency publish for the Canadarm;
# * payload 32,000 lb: the memo's number;
# * booms: graphite-epoxy tubes of about 33 cm (13 in) diameter, as public descriptions of the arm say;
# * **estimates** (no published value used): wall thickness 2.3 mm and an axial Young's modulus of
#   130 GPa, typical of a high-modulus graphite-epoxy laminate.
#
# The whole arm is treated as *one* boom from shoulder to payload, its full mass (joints included) as the
# boom mass, and the orbiter as a fixed hub ($m_R = \infty$).

# %%
import math

import matplotlib.pyplot as plt
import numpy as np

from boomdeploy import Case, SIBoom
from boomdeploy.examples import ShuttleArm
from boomdeploy.reduced import deploy
from boomdeploy.reduced.closed_form import rigid_tau_D

arm = ShuttleArm()                   # the data above, in one place (also used by the claims report)
L = arm.L                            # m, arm length
m_boom = arm.m_arm                   # kg, whole arm taken as the boom
m_payload = arm.m_payload            # kg, the memo's 32,000 lb
D_tube, t_wall, E = arm.D_tube, arm.t_wall, arm.E   # m, m (estimate), Pa (estimate)

I_area = math.pi / 64 * (D_tube**4 - (D_tube - 2 * t_wall) ** 4)   # thin tube: ~ pi D^3 t / 8
EI = E * I_area
assert math.isclose(EI, arm.EI)
print(f"payload {m_payload:.0f} kg,  I = {I_area:.3e} m^4,  EI = {EI:.3e} N m^2")

# %% [markdown]
# ## Sizing the spring for 15 s
#
# A rigid boom on a fixed hub without damping obeys $\ddot\theta + \theta = \pi/2$ in $\tau$, so
# $\theta = (\pi/2)(1 - \cos\tau)$ reaches $\pi/2$ at $\tau_D = \pi/2$. Lock-up after $t_D = 15$ s therefore
# needs $\omega_p = (\pi/2)/t_D$ and $\bar k = \omega_p^2 J$.

# %%
t_D = 15.0                                   # s
J = (m_payload + m_boom / 3) * L**2          # kg m^2
omega_p = rigid_tau_D(0.0) / t_D             # rad/s
kbar = omega_p**2 * J                        # N m/rad

rms = SIBoom(EI=EI, L=L, m_boom=m_boom, m_tip=m_payload, m_hub_half=math.inf, kbar=kbar)
assert math.isclose(kbar, arm.boom().kbar)   # the same sizing as boomdeploy.examples
case = rms.case()
print(f"kbar = {kbar:.4g} N m/rad,  omega_p = {rms.omega_p:.4f} rad/s")
print(f"k = {case.k:.3f},  m_T = {case.m_T:.1f},  m_R = {case.m_R},  zeta = {case.zeta}")
print(f"EI that would give k = 0.10 exactly: {kbar * L / 0.10:.3e} N m^2")

# %% [markdown]
# With these estimates $k \approx 0.14$, close to the memo's 0.10: the same order of magnitude, and well
# below the threshold $k \approx 1$ beyond which the booms bend a lot (the memo finds it for $m_T = 1$;
# notebook 02 shows it). How much of the gap is
# our guess of the tube? At fixed payload, $L$ and $t_D$ the spring is fixed, so $k \propto 1/EI$, and
# for a thin tube $EI \approx E\,\pi D^3 t/8$ grows linearly with the wall thickness $t$:

# %%
t_range = np.linspace(1.5e-3, 4e-3, 50)
fig, ax = plt.subplots(figsize=(6, 3.5))
for E_try in (100e9, 130e9, 160e9):
    I_try = math.pi / 64 * (D_tube**4 - (D_tube - 2 * t_range) ** 4)
    ax.plot(1e3 * t_range, kbar * L / (E_try * I_try), label=f"E = {E_try / 1e9:.0f} GPa")
ax.axhline(0.10, color="k", ls="--", lw=1, label="memo: k = 0.10")
ax.plot(1e3 * t_wall, case.k, "ko", label="our estimate")
ax.set_xlabel("wall thickness $t$ [mm]")
ax.set_ylabel(r"$k = \bar k L / EI$")
ax.set_title("Shuttle arm, 15 s deployment with 32,000 lb payload")
ax.legend()
plt.show()

# %% [markdown]
# A wall of about 3.2 mm, or a stiffer laminate, brings $k$ to 0.10. The point of the memo stands: a
# real arm sized like this is far below the threshold, so a rigid-boom estimate of the deployment time
# is good.
#
# ## Back to seconds and newton metres
#
# Now run the consistent nonlinear equations (level `f4`, notebook 02) on this case and convert the
# nondimensional answers: `SIBoom.seconds` divides $\tau$ by $\omega_p$; `SIBoom.newton_metres`
# multiplies the root moment $M_R/(EI/L)$ by $EI/L$.

# %%
r = deploy(case, "f4", post_lock_periods=2)
print(f"tau_D = {r.tau_D:.4f}  ->  t_D = {rms.seconds(r.tau_D):.2f} s (rigid sizing: {t_D} s)")
print(f"tip deflection at lock-up: w/L = {r.w_lock:.4f}  ->  {r.w_lock * L * 100:.1f} cm")
print(f"peak root moment after lock-up: M_R/(EI/L) = {r.post_lock.M_R_peak:.3f}  ->  "
      f"{rms.newton_metres(r.post_lock.M_R_peak) / 1e3:.0f} kN m")

h = r.histories
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(rms.seconds(h.tau), np.degrees(h.theta), label=r"root rotation $\theta$")
ax.plot(rms.seconds(h.tau), 90 * (1 - np.cos(h.tau)), "--", label="rigid boom")
ax.set_xlabel("time $t$ [s]")
ax.set_ylabel(r"$\theta$ [deg]")
ax.legend()
plt.show()

# %% [markdown]
# ## Damping, and a dimension error in the memo (errata E1)
#
# The memo defines $\zeta = c\,\omega_p / (2\sqrt{\bar k})$. Its units are
# (N m s)(1/s)/$\sqrt{\text{N m}}$ = $\sqrt{\text{N m}}$: not dimensionless, so its value depends on the
# unit system. The form that makes the memo's damping matrix $D = \mathrm{diag}(2\zeta, 0, 0)$ right is
# $\zeta = c\,\omega_p/(2\bar k) = c/(2\sqrt{\bar k J})$ (docs/errata.md, E1), which is what
# `Case`/`SIBoom` use. `SIBoom.from_case` goes back from a nondimensional case (here with 2 % damping) to
# SI for a given $EI$, $L$ and boom mass, including the damper $c$:

# %%
damped = SIBoom.from_case(Case(k=case.k, m_T=case.m_T, m_R=case.m_R, zeta=0.02),
                          EI=EI, L=L, m_boom=m_boom)
print(f"damper for zeta = 0.02: c = {damped.c:.4g} N m s/rad; kbar = {damped.kbar:.4g} N m/rad")

LBF_FT = 0.7375621                 # lbf ft in one N m
for units, c_, kbar_ in (("SI", damped.c, damped.kbar),
                         ("lbf, ft", damped.c * LBF_FT, damped.kbar * LBF_FT)):
    printed = c_ * damped.omega_p / (2 * math.sqrt(kbar_))
    consistent = c_ * damped.omega_p / (2 * kbar_)
    print(f"{units:8s}: memo's formula {printed:7.3f}   c omega_p / (2 kbar) = {consistent:.3f}")

# %% [markdown]
# The memo's formula gives a different number in each unit system; the consistent one gives 0.02 in
# both. Finally the round trip: `from_case` of the undamped case gives back the arm we started from, and
# the nondimensional case of that arm is the same case.

# %%
back = SIBoom.from_case(case, EI=EI, L=L, m_boom=m_boom)
print(f"kbar {back.kbar:.6g} vs {rms.kbar:.6g} N m/rad;  m_tip {back.m_tip:.6g} vs {rms.m_tip:.6g} kg")
assert math.isclose(back.kbar, rms.kbar) and math.isclose(back.m_tip, rms.m_tip)
assert math.isclose(back.case().k, case.k) and math.isclose(back.case().m_T, case.m_T)
