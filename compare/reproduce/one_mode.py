"""Beyond the memo: where its one-mode model and the full model part (the phase of the flexural
ripple of theta at lock-up)."""
from __future__ import annotations

import math
from functools import partial

import numpy as np

from ...case import Case
from ...reduced import closed_form as cf
from .. import figures
from ..engines import ExudynEngine, ReducedEngine


def one_mode_vs_full(run):
    """Where the memo's one-mode model and the full model part: the phase of the flexural ripple at
    lock-up.  The ripple theta - theta_rigid of f4 and Exudyn, their dominant frequencies (FFT),
    and the one-mode omega_2 of eq (13)."""
    rows, curves = [], []
    n, dt = run.plan.exudyn[-1]
    f4, ex = ReducedEngine("f4"), ExudynEngine(n, dt, estimate=False)
    ks = ((0.1, "-"), (0.5, "--"))
    runs = iter(run.deployments([(e, Case(k, zeta=0.0)) for k, _ in ks for e in (f4, ex)]))
    for k, style in ks:
        case = Case(k, zeta=0.0)
        pair = {"f4": next(runs), "exudyn": next(runs)}
        row = {"k": k, "omega_2_one_mode": cf.coupled_frequencies(case)[1]}
        for name, r in pair.items():
            h = r.histories
            t = np.linspace(0, h.tau[-1], 4096)
            ripple = np.interp(t, h.tau, h.theta) - cf.rigid_theta(t, 0.0)
            spec = np.abs(np.fft.rfft((ripple - ripple.mean()) * np.hanning(len(t)), 16 * len(t)))
            freq = np.fft.rfftfreq(16 * len(t), t[1] - t[0]) * 2 * math.pi
            sel = freq > 2.0                  # above the pendulum mode
            row[f"ripple_omega_{name}"] = float(freq[sel][np.argmax(spec[sel])])
            row[f"tau_D_{name}"] = r.tau_D
            row[f"w_lock_{name}"] = r.w_lock
            row[f"ripple_at_lock_{name}"] = float(ripple[-1])
            curves.append((f"{name}, k = {k:g}", t, ripple, {"color": figures.COLORS[name], "ls": style,
                                                              "lw": 1.0}))
        row["phase_drift_at_lock_rad"] = (row["ripple_omega_f4"] - row["ripple_omega_exudyn"]) * row["tau_D_f4"]
        rows.append(row)
    run.save(partial(figures.histories, r"One-mode ($f_4$) against full (Exudyn): flexural ripple of $\theta$", curves,
                               ylabel=r"$\theta - \theta_{rigid}$ [rad]",
                               hline=(0.0, "rigid boom (no ripple)")), "one_mode_vs_full",
             "Beyond the memo: the ripple theta - theta_rigid of the one-mode f4 model and of Exudyn "
             f"(n_el = {n}, dtau = {dt:g}); their frequencies differ, so the phase at lock-up differs")
    run.table(rows, "one_mode_vs_full", "One-mode model against the full model: ripple frequency and phase at lock-up",
              {"exudyn": [n, dt]})
    return rows
