"""What the Exudyn model does with each kind of hub, in one place: a registry keyed by the hub's
class (boomdeploy.scenario.HUBS), so that a new hub kind is its definition in the scenario
package and its entry here.

A ``HubKind`` says whether the hub is a body (its mass and inertia) or the ground, which of its
coordinates are constrained (and how a prescribed one moves), its pose at t = 0, whether it
turns, which rigid motions of the whole system it allows, and what the scenario's checks add.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np
from exudyn.itemInterface import CoordinateConstraint

from .. import scenario as S
from ..case import ParameterError
from .kinds import Kinds

_DIFF_STEP = 1e-6
"""Relative step of the central differences that give a prescribed hub's start velocity."""

HUB_INERTIA_MIN = 1e3 * np.finfo(float).eps
"""The smallest inertia of a free hub over the booms' about its reference point (``booms_inertia``):
the start accelerations solve with the rigid rotation of the whole system next to each boom's
about its root, which differ by the hub's inertia alone; below eps of the booms' it is round-off
and the matrix singular (measured: LinAlgError at 1e-17, runs at 1e-15), 1e3 eps keeps 3 digits."""


class HubMotion:
    """One coordinate of a prescribed hub, f(t), as Exudyn's offset user function.  As for a
    LawCall, an error of its expression (a ParameterError naming it) is kept in ``error`` and
    raised by the runner once Exudyn returns, instead of Exudyn's wrapped traceback."""

    def __init__(self, f):
        self.f, self.error = f, None

    def __call__(self, mbs, t, itemNumber, lOffset):
        try:
            return self.f(t)
        except ParameterError as err:
            self.error = self.error or err
            raise


@dataclass(frozen=True)
class Coordinates:
    """The hub node's coordinate markers (x, y, angle) and the ground's, for constraints."""

    mbs: object
    ground: int
    hub: list

    def fix(self, c: int, **kw) -> None:
        """Hold coordinate c (0 x, 1 y, 2 angle) at 0, or at ``offsetUserFunction``'s value."""
        self.mbs.AddObject(CoordinateConstraint(markerNumbers=[self.ground, self.hub[c]], **kw))


def _unconstrained(hub, coords: Coordinates) -> tuple:
    return ()


def _at_rest(hub) -> tuple[np.ndarray, np.ndarray]:
    return np.zeros(3), np.zeros(3)


def _no_check(hub, sc) -> None:
    pass


@dataclass(frozen=True)
class HubKind:
    """The Exudyn behaviour of one hub class.

    body(hub, sc): (mass, inertia) of the hub's rigid body, None for the ground;
    constrain(hub, coords): adds the constraints on its coordinates, returns the HubMotions of
    prescribed ones; start(hub): (x, y, angle) at t = 0 and their rates; turns: whether the hub
    can rotate (a root off its reference point then needs a revolute joint); rigid_modes(hub,
    ux, uy, ur): the rigid motions of the whole system it allows, from the x, y translations and
    the rotation about its reference point; massless: its body's mass only conditions the
    matrix (left out of energy and momenta); check(hub, sc): ScenarioError for what the
    scenario's own checks leave to combinations."""

    body: Callable
    rigid_modes: Callable
    constrain: Callable = _unconstrained
    start: Callable = _at_rest
    turns: bool = True
    massless: bool = False
    check: Callable = _no_check


HUB_KINDS = Kinds("hub", "boomdeploy.models.hubs")
"""Hub class -> its HubKind (``register``, ``of``)."""
register, of = HUB_KINDS.register, HUB_KINDS.of


def start_pose(hub) -> tuple[np.ndarray, np.ndarray]:
    """(x, y, angle) of the hub at t = 0 and their rates."""
    return of(hub).start(hub)


def booms_inertia(sc: S.Scenario) -> float:
    """An upper bound of the booms' (and tips') rotary inertia about the hub's reference point:
    each boom's mass and tip mass at the distance of its tip, |root| + L, and the tip inertia."""
    return sum((b.mass + b.tip_mass) * (math.hypot(*b.root) + b.length) ** 2 + b.tip_inertia for b in sc.booms)


# --- the built-in kinds -----------------------------------------------------------------------

def _guided_body(hub: S.GuidedHub, sc):
    """It does not turn: the inertia only conditions the matrix."""
    return hub.mass, 0.5 * hub.mass * (0.1 * max(b.length for b in sc.booms)) ** 2


def _guided_constraints(hub: S.GuidedHub, coords: Coordinates) -> tuple:
    """Along an axis the other coordinate is fixed, else x = (d_x / d_y) y (or y = (d_y / d_x) x,
    the larger component dividing); the angle is fixed."""
    d, c = hub.direction, coords.hub
    if d[0] == 0.0 or d[1] == 0.0:
        coords.fix(0 if d[0] == 0.0 else 1)
    elif abs(d[1]) >= abs(d[0]):
        coords.mbs.AddObject(CoordinateConstraint(markerNumbers=[c[0], c[1]], factor1=d[0] / d[1]))
    else:
        coords.mbs.AddObject(CoordinateConstraint(markerNumbers=[c[1], c[0]], factor1=d[1] / d[0]))
    coords.fix(2)
    return ()


def _free_hub_check(hub: S.FreeHub, sc) -> None:
    if hub.inertia < HUB_INERTIA_MIN * booms_inertia(sc):
        raise S.ScenarioError(f"hub.inertia = {hub.inertia:g} is round-off next to the booms' inertia about the hub, "
                              f"~{booms_inertia(sc):.3g}: it must be at least {HUB_INERTIA_MIN:.3g} of it, "
                              f"{HUB_INERTIA_MIN * booms_inertia(sc):.3g}")


def _prescribed_body(hub: S.PrescribedHub, sc):
    """Mass and inertia only condition the matrix."""
    mass = sum(b.mass for b in sc.booms)
    return mass, mass * max(b.length for b in sc.booms) ** 2


def _prescribed_constraints(hub: S.PrescribedHub, coords: Coordinates) -> tuple:
    motion = tuple(HubMotion(f) for f in (hub.x, hub.y, hub.angle))
    for c, f in enumerate(motion):
        coords.fix(c, offsetUserFunction=f)
    return motion


def _prescribed_start(hub: S.PrescribedHub):
    """The functions' values at t = 0 and their rates by central differences."""
    fs, h = (hub.x, hub.y, hub.angle), _DIFF_STEP
    return np.array([f(0.0) for f in fs]), np.array([(f(h) - f(-h)) / (2 * h) for f in fs])


register(S.FixedHub, HubKind(body=lambda hub, sc: None, rigid_modes=lambda hub, ux, uy, ur: [], turns=False))
register(S.GuidedHub, HubKind(body=_guided_body, constrain=_guided_constraints, turns=False,
                              rigid_modes=lambda hub, ux, uy, ur: [hub.direction[0] * ux + hub.direction[1] * uy]))
register(S.FreeHub, HubKind(body=lambda hub, sc: (hub.mass, hub.inertia),
                            rigid_modes=lambda hub, ux, uy, ur: [ux, uy, ur], check=_free_hub_check))
register(S.PrescribedHub, HubKind(body=_prescribed_body, constrain=_prescribed_constraints, start=_prescribed_start,
                                  rigid_modes=lambda hub, ux, uy, ur: [], massless=True))
