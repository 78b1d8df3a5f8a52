"""One unit system for the Case and the Scenario (boomdeploy.units): every kind round-trips, the
derived kinds follow from time, length and moment by dimensional analysis, and an SI boom's
scenario and its Case give the same nondimensional numbers (tests/test_layers.py holds the import
graph free of cycles)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from boomdeploy import ParameterError, SIBoom
from boomdeploy import scenario as S
from boomdeploy import units as U

BOOM = SIBoom(EI=1.0e6, L=6.4, m_boom=100.0, m_tip=500.0, m_hub_half=1000.0, kbar=2.0e4, c=3.0e3)
SYSTEMS = [U.Scales(), U.Scales(time=1.0451, length=6.4, moment=1.5625e5), U.Scales(time=3e-7, length=2e4, moment=7e-3),
           BOOM.scales]


@pytest.mark.parametrize("scales", SYSTEMS, ids=str)
@pytest.mark.parametrize("kind", U.UNITS + (None,))
def test_every_kind_round_trips_si_to_nondimensional_and_back(scales, kind):
    x = np.array([2.5, -1e-3, 0.0, 7e5])
    assert np.allclose(scales.nondimensional(scales.dimensional(x, kind), kind), x, rtol=4e-16, atol=0)
    assert np.allclose(scales.dimensional(scales.nondimensional(x, kind), kind), x, rtol=4e-16, atol=0)
    assert scales.unit(kind) == (1.0 if kind is None else U.unit(kind, scales.time, scales.length, scales.moment))


@pytest.mark.parametrize("scales", SYSTEMS, ids=str)
def test_the_derived_kinds_follow_from_time_length_and_moment(scales):
    u = scales.unit
    assert u("time") == scales.time and u("length") == scales.length and u("moment") == scales.moment
    assert u("rate") * u("time") == pytest.approx(1.0, rel=1e-15)
    assert u("energy") == u("moment")                                                   # N m = J
    assert u("force") * u("length") == pytest.approx(u("moment"), rel=1e-15)
    assert u("mass") * (u("length") / u("time")) ** 2 == pytest.approx(u("energy"), rel=1e-15)   # m v^2
    assert u("linear_momentum") == pytest.approx(u("mass") * u("length") / u("time"), rel=1e-15)
    assert u("angular_momentum") == pytest.approx(u("linear_momentum") * u("length"), rel=1e-15)


def test_the_siboom_converts_by_its_scales_the_memo_units():
    s = BOOM.scales
    assert (s.time, s.length, s.moment) == (1.0 / BOOM.omega_p, BOOM.L, BOOM.EI / BOOM.L)
    for kind in U.UNITS:
        assert BOOM.unit(kind) == s.unit(kind)
        assert BOOM.si(2.5, kind) == s.dimensional(2.5, kind)
        assert BOOM.nondimensional(2.5, kind) == s.nondimensional(2.5, kind)
    assert (BOOM.seconds(1.0), BOOM.metres(1.0), BOOM.newton_metres(1.0)) == (s.time, s.length, s.moment)


def test_a_bad_kind_or_scale_is_refused_by_name():
    with pytest.raises(ParameterError, match="unit kind must be one of time, length"):
        U.Scales().unit("charge")
    with pytest.raises(ParameterError, match="unit kind"):
        BOOM.si(1.0, "charge")
    for bad in (0.0, -1.0, math.inf, 1e39):
        with pytest.raises(ParameterError, match=r"^scales\.length "):
            U.Scales(length=bad).check()


# The dimension of each parameter of the memo's scenario as powers of (time, length, moment).
DIMENSIONS = {"mass": (2, -2, 1), "inertia": (2, 0, 1), "length": (0, 1, 0), "EI": (0, 1, 1),
              "mass_per_length": (2, -3, 1), "tip_mass": (2, -2, 1), "tip_inertia": (2, 0, 1), "EA": (0, -1, 1),
              "root": (0, 1, 0), "stiffness": (0, 0, 1), "damping": (1, 0, 1), "time": (1, 0, 0), "after": (1, 0, 0)}


def nondimensional_numbers(sc: S.Scenario) -> dict:
    """Every dimensional number of a scenario over its own Scales, by where it is."""
    s = sc.scales

    def over(name, x):
        t, l, m = DIMENSIONS[name]
        return np.asarray(x, dtype=float) / (s.time**t * s.length**l * s.moment**m)

    out = {f"hub.{n}": over(n, getattr(sc.hub, n)) for n in ("mass", "inertia") if hasattr(sc.hub, n)}
    out["end.time"], out["end.after"] = over("time", sc.end.time), over("after", sc.end.after)
    for i, b in enumerate(sc.booms):
        out |= {f"boom[{i}].{n}": over(n, getattr(b, n))
                for n in ("length", "EI", "mass_per_length", "tip_mass", "tip_inertia", "EA", "root")}
        out |= {f"boom[{i}].drive.{n}": over(n, getattr(b.drive, n)) for n in ("stiffness", "damping")}
    return out


@pytest.mark.parametrize("boom", [BOOM, SIBoom(EI=3.0, L=0.2, m_boom=0.05, m_tip=0.0, m_hub_half=math.inf, kbar=60.0)],
                         ids=["guided-hub", "fixed-hub"])
@pytest.mark.parametrize("full", [False, True], ids=["half", "full"])
def test_an_si_boom_scenario_and_its_case_give_the_same_nondimensional_numbers(boom, full):
    """models.si_scenario (the boom in SI, over its SIBoom scales) and models.memo_scenario of its
    Case (in the memo's units, scales 1): the same numbers once nondimensional."""
    from boomdeploy.models import memo_scenario, si_scenario

    si, memo = si_scenario(boom, full=full), memo_scenario(boom.case(), full=full)
    a, b = nondimensional_numbers(si), nondimensional_numbers(memo)
    assert a.keys() == b.keys() and len(a) >= 10
    for name in a:
        assert np.allclose(a[name], b[name], rtol=1e-12, atol=1e-300), (name, a[name], b[name])
    assert memo.scales == U.Scales() and si.scales == boom.scales
