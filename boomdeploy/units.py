"""One unit system for the Case and the Scenario: how outputs are made nondimensional.

A unit system is three sizes, of time, length and moment; every other kind of quantity follows
from them (``unit``).  The memo's is time 1/omega_p (tau = omega_p t, eq 5), length L and moment
EI/L (M_R over EI/L), which ``SIBoom.scales`` gives in SI; a scenario's ``Scales`` are the user's
(the default 1, 1, 1: its outputs are already nondimensional).  Both convert through ``Scales``,
so an SI boom's scenario and its Case give the same nondimensional numbers.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

from .checks import ParameterError, positive

UNITS = ("time", "length", "rate", "moment", "energy", "force", "mass", "linear_momentum", "angular_momentum")
"""The kinds of quantity a unit system converts (an angle needs none)."""


MAGNITUDE = 1e38
"""The largest magnitude of a scenario's dimensional parameters (lengths, masses, inertias,
stiffnesses, dampers, torques, times, scales), and 1 / MAGNITUDE the smallest nonzero one.  The
model forms products and ratios of up to eight of them: the Newton residual's squared 2-norm
(EA / h q)^2, the iteration matrix's mass term rho h^3 / (beta dt^2) next to its stiffness EI / h^3,
the frequencies' squares EI / (rho A L^4), the energies u' M v.  With every factor within
10^(+-308/8) = 10^(+-38) each such product stays inside double precision's normal range
(2.2e-308 .. 1.8e308), so none overflows to inf or underflows to 0 (numpy's 'overflow' and
'invalid value' warnings, Exudyn's 'matrix is not factorized').  Ratios that can still be too
far apart for the solver (a step too long for the stiffest mode) are checked when a run starts
(models.outputs.check_request)."""


def sized(check, name: str, value) -> float:
    """``check(name, value)`` (checks.positive, nonnegative or real), refused by name if nonzero and
    outside MAGNITUDE's range."""
    x = check(name, value)
    if x != 0 and not 1 / MAGNITUDE <= abs(x) <= MAGNITUDE:
        raise ParameterError(f"{name} must be within {1 / MAGNITUDE:g} .. {MAGNITUDE:g} in magnitude (or 0 where 0 "
                             f"is allowed): the products the model forms must stay within double precision, "
                             f"got {x:g}")
    return x


def unit(kind: str, time: float, length: float, moment: float) -> float:
    """The size of one unit of ``kind`` in a unit system whose time, length and moment units are
    given (the memo's: 1/omega_p, L, EI/L).  Energy is a moment (N m = J), force moment / length,
    mass moment time^2 / length^2, linear momentum moment time / length, angular momentum moment
    time, rate 1 / time."""
    units = {"time": time, "length": length, "rate": 1.0 / time, "moment": moment, "energy": moment,
             "force": moment / length, "mass": moment * time**2 / length**2,
             "linear_momentum": moment * time / length, "angular_momentum": moment * time}
    if kind not in units:
        raise ParameterError(f"unit kind must be one of {', '.join(UNITS)}, got {kind!r}")
    return units[kind]


@dataclass(frozen=True)
class Scales:
    """A unit system: the units of the nondimensional outputs, time (e.g. 1/omega_p), length (L)
    and moment (EI/L); the other kinds follow (``unit``).  A scenario's ``scales`` and an SIBoom's
    (the memo's)."""

    time: float = 1.0
    length: float = 1.0
    moment: float = 1.0

    def check(self, where="scales"):
        for f in fields(self):
            object.__setattr__(self, f.name, sized(positive, f"{where}.{f.name}", getattr(self, f.name)))

    def unit(self, kind: str | None) -> float:
        """One nondimensional unit of ``kind`` (None: an angle, 1) in this system's units."""
        return 1.0 if kind is None else unit(kind, self.time, self.length, self.moment)

    def dimensional(self, x, kind: str | None):
        """A nondimensional value (or array) of ``kind`` in this system's units."""
        return x * self.unit(kind)

    def nondimensional(self, x, kind: str | None):
        """A value (or array) of ``kind`` in this system's units, made nondimensional."""
        return x / self.unit(kind)
