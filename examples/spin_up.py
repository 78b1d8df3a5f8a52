"""The spin-up beam (examples/spin_up.toml) on the Exudyn model, beside a linear modal model
without geometric stiffening (the "conventional" model of Kane, Ryan & Banerjee 1987).

    python examples/spin_up.py          # prints the tip deflection of both at a few times

Linear model, in the hub's rotating frame, of the transverse deflection v(x, t) of the beam
clamped at the hub's centre, with the axial motion and the centrifugal axial force dropped:
rho A (v_tt + Omega' x - Omega^2 v) + EI v_xxxx = 0.  Once Omega exceeds the first bending
frequency (3.80 rad/s) the term -Omega^2 v makes that mode unstable and the model diverges; the
consistent nonlinear model (the ANCF cable) carries the axial force rho A Omega^2 (L^2 - x^2)/2
that stiffens the beam: the memo's point about consistent nonlinear terms, on the classic case.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import eigh

from boomdeploy import scenario as S
from boomdeploy.reduced.beam_fe import matrices

FILE = Path(__file__).with_name("spin_up.toml")
T_S, OMEGA_S = 15.0, 6.0   # spin-up time [s] and final rate [rad/s]


def rate(t: float) -> tuple[float, float]:
    """Omega and Omega' of theta(t) = (6/15)[t^2/2 + (15/(2 pi))^2 (cos(2 pi t/15) - 1)], then 6t - 45."""
    if t > T_S:
        return OMEGA_S, 0.0
    w = 2 * math.pi / T_S
    return OMEGA_S / T_S * (t - math.sin(w * t) / w), OMEGA_S / T_S * (1 - math.cos(w * t))


def linear_tip(boom: S.Boom, times, n_modes: int = 4, n_el: int = 16) -> np.ndarray:
    """Tip deflection v(L, t) [m] of the linear modal model (module docstring) at ``times``:
    cantilever modes of cubic Hermite elements (boomdeploy.reduced.beam_fe), in s = x/L,
    M a'' + (EI / (rho A L^4) K - Omega^2 M) a = -Omega' M u_s with u_s the nodal values of s."""
    K, M = matrices(math.inf, 0.0, n_el)
    lam, Phi = eigh(K, M)                              # Phi^T M Phi = I
    lam, Phi = lam[:n_modes], Phi[:, :n_modes]
    c = boom.EI / (boom.mass_per_length * boom.length**4)
    s = np.repeat(np.arange(1, n_el + 1) / n_el, 2)
    u_s = np.where(np.arange(2 * n_el) % 2 == 0, s, 1.0)   # (value, slope) of v = s at nodes 1..n
    f = Phi.T @ M @ u_s

    def rhs(t, y):
        Om, dOm = rate(t)
        q, qd = y[:n_modes], y[n_modes:]
        return np.concatenate([qd, -dOm * f - (c * lam - Om**2) * q])

    sol = solve_ivp(rhs, (0.0, float(times[-1])), np.zeros(2 * n_modes), method="DOP853", t_eval=times,
                    rtol=1e-10, atol=1e-12)
    return boom.length * (Phi[-2] @ sol.y[:n_modes])


def main() -> None:
    from boomdeploy.models.outputs import simulate_scenario

    sc = S.read(FILE)
    r = simulate_scenario(sc)
    times = np.array([2.0, 4.0, 6.0, 8.0, 10.0, 15.0, 20.0])
    exudyn = np.interp(times, r.t, r.series["tip_y_hub[0]"])
    linear = linear_tip(sc.booms[0], times)
    print(f"{'t [s]':>6} {'Exudyn ANCF v_tip [m]':>22} {'linear, no stiffening [m]':>26}")
    for t, a, b in zip(times, exudyn, linear):
        print(f"{t:6.1f} {a:22.5f} {b:26.5g}")


if __name__ == "__main__":
    main()
