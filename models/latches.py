"""What the Exudyn model does with each kind of latch, in one place: a registry keyed by the
latch's class (boomdeploy.scenario.LATCHES), so that a new latch kind is its definition in the
scenario package and its entry here.

A ``LatchKind`` says which Exudyn item engages at lock-up, whether locking is a perfectly
plastic impact (boomdeploy.impact.plastic_impact), whether the drive stays on, the sign of the
moment its sensor reads, and its stiffness and potential for the run's checks and energies.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from exudyn.itemInterface import ObjectConnectorTorsionalSpringDamper, ObjectJointGeneric

from .. import scenario as S
from .kinds import Kinds


def _nothing(latch, mbs, markers, angle_node) -> None:
    return None


def _no_stiffness(latch) -> float:
    return 0.0


def _no_energy(latch, theta, lock_angle):
    return np.zeros(len(theta))


@dataclass(frozen=True)
class LatchKind:
    """The Exudyn behaviour of one latch class.

    add(latch, mbs, markers, angle_node): adds the item that engages at lock-up (inactive until
    then) between ``markers`` (the hub's lock-direction frame and the root's rigid marker) and
    returns its number, None where nothing engages; ``angle_node()`` makes the node of a
    torsional connector's continuous angle.  jumps: locking is a plastic impact; keeps_drive:
    the drive stays on after lock-up; moment_sign: the item's TorqueLocal times this and the
    boom's sense is the moment on the root in the theta sense (``assembly.latch_moment``);
    stiffness(latch): the root stiffness it adds once locked; energy(latch, theta, lock_angle):
    its potential per sample once locked; describe(latch): its name in a run's info."""

    add: Callable = _nothing
    jumps: bool = False
    keeps_drive: bool = False
    moment_sign: float = 1.0
    stiffness: Callable = _no_stiffness
    energy: Callable = _no_energy
    describe: Callable = lambda latch: latch.kind


LATCH_KINDS = Kinds("latch", "boomdeploy.models.latches")
"""Latch class -> its LatchKind (``register``, ``of``)."""
register, of = LATCH_KINDS.register, LATCH_KINDS.of


def _rigid_joint(latch, mbs, markers, angle_node) -> int:
    """A joint on the root's relative rotation: its reaction is the latch moment."""
    return mbs.AddObject(ObjectJointGeneric(markerNumbers=markers, constrainedAxes=[0, 0, 0, 0, 0, 1],
                                            activeConnector=False))


def _spring_connector(latch, mbs, markers, angle_node) -> int:
    """A torsional spring-damper relaxed at the lock angle (its angle node follows alpha while it
    is inactive too)."""
    return mbs.AddObject(ObjectConnectorTorsionalSpringDamper(
        markerNumbers=markers, nodeNumber=angle_node(), stiffness=latch.stiffness, damping=latch.damping,
        activeConnector=False))


def _spring_energy(latch, theta, lock_angle):
    return 0.5 * latch.stiffness * (theta - lock_angle) ** 2


register(S.RigidLatch, LatchKind(add=_rigid_joint, jumps=True, describe=lambda latch: "rigid-plastic"))
# the connector's TorqueLocal k alpha + c alpha' enters the root's equations with a minus sign
register(S.SpringLatch, LatchKind(add=_spring_connector, moment_sign=-1.0, stiffness=lambda latch: latch.stiffness,
                                  energy=_spring_energy,
                                  describe=lambda latch: f"compliant k={latch.stiffness} c={latch.damping}"))
register(S.NoLatch, LatchKind(keeps_drive=True))
