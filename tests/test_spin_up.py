"""The spin-up beam (examples/spin_up.toml, Kane, Ryan & Banerjee 1987) on the Exudyn model and
the linear modal model without geometric stiffening beside it (examples/spin_up.py)."""
import dataclasses as dc
import importlib.util
from pathlib import Path

import numpy as np
import pytest

from boomdeploy import Status
from boomdeploy import scenario as S
from boomdeploy.models.outputs import simulate_scenario

EXAMPLE = Path(__file__).parents[1] / "examples" / "spin_up.py"
spec = importlib.util.spec_from_file_location("spin_up_example", EXAMPLE)
spin_up = importlib.util.module_from_spec(spec)
spec.loader.exec_module(spin_up)


def run(n_el, dt, t_end=10.0):
    sc = S.read(spin_up.FILE)
    sc = dc.replace(sc, booms=(dc.replace(sc.booms[0], n_el=n_el),), solver=S.Solver(dt=dt), end=S.End(t_end))
    return simulate_scenario(sc)


@pytest.fixture(scope="module")
def runs():
    return {(n, dt): run(n, dt) for n, dt in ((4, 0.02), (8, 0.02), (16, 0.02), (8, 0.04), (8, 0.01))}


def peak(r):
    """The tip's largest deflection in the rotating frame [m] (negative: it lags) and its time."""
    y = r.series["tip_y_hub[0]"]
    i = int(np.argmin(y))
    return y[i], r.t[i]


def test_tip_deflection_converges_in_mesh_and_step(runs):
    assert all(r.status is Status.LOCKED for r in runs.values())     # clamped from the start
    mesh = [peak(runs[n, 0.02])[0] for n in (4, 8, 16)]
    step = [peak(runs[8, dt])[0] for dt in (0.04, 0.02, 0.01)]
    assert abs(mesh[2] - mesh[1]) < 0.1 * abs(mesh[1] - mesh[0])
    assert abs(step[2] - step[1]) < 0.5 * abs(step[1] - step[0])      # second order in dt: ~1/4
    assert abs(step[2] - step[1]) < 2e-3 and -0.6 < step[2] < -0.55  # m: bounded, ~6 % of L
    assert 6.0 < peak(runs[8, 0.01])[1] < 7.5                         # s: during the spin-up


def test_linear_model_without_stiffening_agrees_slowly_then_diverges(runs):
    r = runs[8, 0.01]
    times = np.array([1.0, 2.0, 6.0, 10.0])
    exudyn = np.interp(times, r.t, r.series["tip_y_hub[0]"])
    linear = spin_up.linear_tip(S.read(spin_up.FILE).booms[0], times)
    # Omega^2 << omega_1^2 = 14.4 (rad/s)^2: the stiffening is negligible, both models agree
    np.testing.assert_allclose(linear[:2], exudyn[:2], rtol=2e-3)
    # past Omega = omega_1 (t ~ 8.5 s) the first mode of the linear model is unstable
    assert abs(linear[2]) > 1.2 * abs(exudyn[2])
    assert abs(linear[3]) > 100 * abs(exudyn[3]) and abs(exudyn[3]) < 0.05 * 10.0


def test_centrifugal_stretch_at_constant_rate():
    """Held at 6 rad/s the axial force rho A Omega^2 (L^2 - x^2)/2 stretches the beam by
    rho A Omega^2 L^3 / (3 EA) (5.14e-4 m): the tip's radial position, averaged over the last
    seconds (the residual vibration), is L plus that."""
    r = run(8, 0.02, t_end=20.0)
    b = r.scenario.booms[0]
    stretch = b.mass_per_length * 6.0**2 * b.length**3 / (3 * b.EA)
    late = r.t > 17.0
    assert np.mean(r.series["tip_x_hub[0]"][late]) - b.length == pytest.approx(stretch, rel=0.03)
    assert np.max(np.abs(r.series["tip_y_hub[0]"][late])) < 0.01
