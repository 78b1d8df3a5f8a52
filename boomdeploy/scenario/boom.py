"""A flexible boom of a scenario: its geometry, material, tip, drives, lock-up and latch."""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from typing import Union

from ..checks import ParameterError, nonnegative, positive, real
from ..units import sized
from .parts import DRIVES, LATCHES, REST, Drive, Latch, NoDrive, RigidLatch, vector

N_EL_MAX = 2**31 - 1
"""The most elements a boom may have: Exudyn numbers its nodes and objects with 32-bit ints (the
cost guard, models.run.check_budget, refuses far fewer unless allow_expensive)."""

ROOT_LIMIT = 1e6
"""The largest distance of a boom's root from the hub's reference point, in lengths of that boom:
node positions are root + i h, and at 1e6 L they keep 10 digits of an element's length h
(eps 1e6 L / h = 2.2e-10 n_el)."""


@dataclass(frozen=True)
class Boom:
    """One flexible boom (``n_el`` ANCF cable elements).

    length, EI (bending stiffness), mass_per_length, EA (axial stiffness; None: 1e5 EI / L^2, an
    axial strain ~1e-5 of the bending scale; stiff drives want more, see models.build.AXIAL_STRAIN),
    tip_mass and tip_inertia (a point mass and its rotary inertia on the tip), root (position in
    the hub frame), direction (of the boom at the start, hub frame), sense (+1 counter-clockwise,
    -1 clockwise), drive, lock_angle (theta at lock-up, relative to the hub, in [0, pi]; 0:
    clamped from the start; pi: it never locks, a boom folded back onto its hub is not a
    lock-up; ``free``; theta is followed continuously, and a lock-up is theta reaching the lock
    angle from below), latch, name."""

    length: float
    EI: float
    mass_per_length: float
    tip_mass: float = 0.0
    tip_inertia: float = 0.0
    EA: float | None = None
    root: tuple = (0.0, 0.0)
    direction: tuple = (0.0, 1.0)
    sense: int = -1
    drive: Union[Drive, tuple] = field(default_factory=NoDrive)
    lock_angle: float = math.pi / 2
    latch: Latch = field(default_factory=RigidLatch)
    n_el: int = 16
    name: str = ""

    def check(self, where="boom"):
        for name in ("length", "EI", "mass_per_length"):
            object.__setattr__(self, name, sized(positive, f"{where}.{name}", getattr(self, name)))
        for name in ("tip_mass", "tip_inertia"):
            object.__setattr__(self, name, sized(nonnegative, f"{where}.{name}", getattr(self, name)))
        if self.EA is not None:
            object.__setattr__(self, "EA", sized(positive, f"{where}.EA", self.EA))
        object.__setattr__(self, "root", vector(f"{where}.root", self.root))
        if math.hypot(*self.root) > ROOT_LIMIT * self.length:
            raise ParameterError(f"{where}.root must lie within {ROOT_LIMIT:g} lengths ({where}.length = "
                                 f"{self.length:g}) of the hub's reference point, got {self.root}")
        object.__setattr__(self, "direction", vector(f"{where}.direction", self.direction, unit=True))
        if self.sense not in (1, -1) or isinstance(self.sense, bool):
            raise ParameterError(f"{where}.sense must be +1 (counter-clockwise) or -1 (clockwise), got {self.sense!r}")
        lock = real(f"{where}.lock_angle", self.lock_angle)
        if not 0.0 <= lock <= math.pi:   # theta starts at 0 and grows in the boom's sense
            raise ParameterError(f"{where}.lock_angle must be in [0, pi] (0: clamped from the start, pi: it "
                                 f"never locks), got {lock}")
        object.__setattr__(self, "lock_angle", lock)
        n = self.n_el
        if isinstance(n, bool) or not isinstance(n, numbers.Integral) or not 1 <= n <= N_EL_MAX:
            shown = f"an integer of {len(str(n))} digits" if isinstance(n, numbers.Integral) and n > N_EL_MAX else repr(n)
            raise ParameterError(f"{where}.n_el must be an integer >= 1 and <= {N_EL_MAX}, got {shown}")
        object.__setattr__(self, "n_el", int(self.n_el))   # numpy's integers too (a sweep over np.arange)
        if not isinstance(self.name, str):
            raise ParameterError(f"{where}.name must be a string, got {self.name!r}")
        if isinstance(self.drive, (list, tuple)):
            if not self.drive:
                raise ParameterError(f"{where}.drive must be a drive or a non-empty tuple of drives (none: NoDrive())")
            object.__setattr__(self, "drive", tuple(self.drive))
            parts = [(f"drive[{j}]", d, DRIVES) for j, d in enumerate(self.drive)]
        else:
            parts = [("drive", self.drive, DRIVES)]
        for part, value, kinds in parts + [("latch", self.latch, LATCHES)]:
            if type(value) not in kinds.values():
                raise ParameterError(f"{where}.{part} must be one of {', '.join(c.__name__ for c in kinds.values())}, "
                                     f"got {value!r}")
            value.check(f"{where}.{part}")

    @property
    def drives(self) -> tuple:
        """The root drives, whose torques add (one drive: a tuple of one)."""
        return self.drive if isinstance(self.drive, tuple) else (self.drive,)

    def drive_torque(self, theta, theta_dot, t, state=REST) -> float:
        """The sum of the drives' torques (theta sense)."""
        return sum(d.torque_at(theta, theta_dot, t, state, self.lock_angle) for d in self.drives)

    def drive_potential(self, theta):
        """The drives' potential energy at theta (an array for an array)."""
        return sum(d.potential(theta, self.lock_angle) for d in self.drives)

    @property
    def mass(self) -> float:
        return self.mass_per_length * self.length

    @property
    def clamped(self) -> bool:
        """Locked from the start (lock angle 0)."""
        return self.lock_angle == 0.0

    @property
    def free(self) -> bool:
        """Never locks (lock angle pi): no lock-up is looked for."""
        return self.lock_angle == math.pi

    @property
    def clamped_frequency(self) -> float:
        """First natural frequency of the boom clamped at its root (rad per time unit): Rayleigh's
        estimate with the static tip-load shape, omega^2 = 3 EI / (L^3 (tip_mass + 33/140 m L)),
        exact without beam mass and 1.5 % high without a tip mass (3.568 against the exact
        3.516 sqrt(EI / (m L^4))); the tip inertia is left out."""
        return math.sqrt(3.0 * self.EI / (self.length**3 * (self.tip_mass + 33.0 / 140.0 * self.mass)))
