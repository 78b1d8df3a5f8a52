"""Lock-up location: the root angles followed through a run, the once-per-step crossing test, the
step that crossed redone to land on the lock angle, and the latch at the located state.

Lock-up (memo: "when the boom root has deployed through a 90 degree angle the root joint is
assumed to lock-up and become perfectly rigid"): the integration stops after the first step whose
end has theta >= the lock angle; that step is then redone from its start state with the step size
that lands on it (Brent's method on the step size, to ~1e-13 in tau).  The redone step is a
restart of the integrator (accelerations recomputed from the equations of motion), because
Exudyn gives no way to set the generalized-alpha algorithmic accelerations back.
"""
from __future__ import annotations

import math

import exudyn as exu
import numpy as np
from scipy.optimize import brentq
from scipy.sparse.linalg import splu

from ..impact import plastic_impact
from ..result import Failure, RunFailure

from . import assembly as A
from . import geometry as G
from . import latches as LK
from .solver import linearized, mass_matrix, settings, solve

LOCK_RESOLUTION = 1e-6  # theta' at a crossing below which Newton's tolerance decides its time

SIMULTANEOUS = 1e-9
"""rad: booms this close to their lock angle when the first one locks latch at the same instant
(the two booms of the symmetric full model reach pi/2 together to round-off)."""


def state(model, configuration):
    q, v = model.coordinates(configuration)
    return np.array(q), np.array(v)


class RootAngles:
    """The booms' root angles theta relative to the hub, followed continuously through the run.
    assembly.root_angle is atan2's, in (-pi, pi]; the boom is not bound to that interval: each
    angle read is taken as the one of its 2 pi class nearest to the boom's last kept angle
    (``last``, from the start state on), as numpy.unwrap does along a history.  So a lock-up is
    theta reaching lock_angle from below: a boom turned backwards past -pi does not latch where
    atan2 wraps, and a lock angle near pi is caught however the step straddles pi.  Where theta
    never wraps (the memo's runs) the angle is atan2's, bit for bit."""

    def __init__(self, model: A.Model, q, v):
        self.last = {b.index: model.root_angle(b, q, v)[0] for b in model.booms}

    def at(self, b, theta: float) -> float:
        """Boom b's continuous angle for the wrapped reading theta."""
        ref = self.last[b.index]
        return theta + 2 * math.pi * round((ref - theta) / (2 * math.pi))

    def gap(self, model: A.Model, booms, q, v) -> float:
        """max over ``booms`` of theta - lock_angle: >= 0 once one of them has reached its lock."""
        return max(self.at(b, model.root_angle(b, q, v)[0]) - b.boom.lock_angle for b in booms)

    def keep(self, model: A.Model, booms, q, v) -> None:
        """The angles of ``booms`` at the state (q, v) that the run keeps."""
        for b in booms:
            self.last[b.index] = self.at(b, model.root_angle(b, q, v)[0])


def crossing_test(model: A.Model, booms, angles: RootAngles):
    """A cheap once-per-step test on the coordinates q alone: has any of ``booms`` reached its
    lock angle relative to the hub (``RootAngles.gap`` >= 0, the same angle as
    assembly.root_angle)?  A step that has not is kept in ``angles``; one that has is redone
    from its start (``locate``), whose angles stay the last kept."""
    if not booms:
        return lambda q: False
    hub = None if model.hub_node is None else int(model.node_indices(model.hub_node)[2])
    rows = [(int(model.node_indices(b.nodes[0])[2]), int(model.node_indices(b.nodes[0])[3]), b.refs[0][2],
             b.refs[0][3], b) for b in booms]

    def crossed(q):
        now = []
        for ix, iy, rx, ry, b in rows:
            d = b.direction if hub is None else G.turned(b.direction, q[hub])
            theta = angles.at(b, G.root_angle((rx + q[ix], ry + q[iy]), d, b.sense))
            if theta >= b.boom.lock_angle:
                return True
            now.append(theta)
        angles.last.update((b.index, theta) for (*_, b), theta in zip(rows, now))
        return False

    return crossed


def _step(model: A.Model, booms, angles, q, v, tau0, h, spectral_radius):
    """One restarted step of size h from state (q, v) at tau0: (gap, q1, v1)."""
    model.set_initial(q, v)
    model.mbs.SetPostStepUserFunction(0)
    solve(model, settings(h, tau0, tau0 + h, spectral_radius, scenario=model.scenario))
    q1, v1 = state(model, exu.ConfigurationType.Current)
    return angles.gap(model, booms, q1, v1), q1, v1


def locate(model: A.Model, angles: RootAngles, q, v, tau0, dtau, spectral_radius, booms=None):
    """The step size h* in (0, 2 dtau] where the first of ``booms`` (default: all) reaches its
    lock angle (``angles``: the run's, kept at the step's start), and the state there: Brent on
    the step size of the redone step.

    The gap < 0 at tau0 and >= 0 at tau0 + dtau on the main run; the restarted step may differ
    slightly, hence the bracket is widened to 2 dtau if needed.  Returns (h*, q*, v*)."""
    booms = model.booms if booms is None else booms
    hi = dtau
    for _ in range(2):
        if _step(model, booms, angles, q, v, tau0, hi, spectral_radius)[0] >= 0:
            break
        hi *= 2
    else:
        raise RunFailure(Failure.LOCKUP_LOST, "lock-up crossing lost when the last step was redone")
    gap0 = angles.gap(model, booms, q, v)   # the gap at h = 0 is the start state's: no solve.  A solve of
    if gap0 >= 0:                     # a step of 1e-9 dtau is ill-conditioned (1/h^2 in the iteration
        return 0.0, q, v              # matrix) and failed Newton on four booms on a free hub, dt 5e-4

    def gap(h):
        return gap0 if h == 0.0 else _step(model, booms, angles, q, v, tau0, h, spectral_radius)[0]
    try:
        h_star = brentq(gap, 0.0, hi, xtol=1e-13, rtol=4 * np.finfo(float).eps, maxiter=60)
    except RuntimeError:
        raise RunFailure(Failure.LOCKUP_LOST, "Brent iteration on the lock-up step did not converge") from None
    _, q1, v1 = _step(model, booms, angles, q, v, tau0, h_star, spectral_radius)
    return h_star, q1, v1


def latch(model: A.Model, q, v, settings_, booms=None):
    """Lock ``booms`` (default: all) at state (q, v); returns (v after the latch, kinetic energy lost).

    A latch that jumps (latches.LatchKind.jumps: the rigid one) is a perfectly plastic impact on
    the Jacobian G of all constraints once locked (boomdeploy.impact.plastic_impact); a compliant
    latch engages without a jump; so does NoLatch (nothing engages).
    """
    booms = model.booms if booms is None else booms
    model.set_initial(q, v)
    for b in booms:
        model.set_locked(b, True)
    if not any(LK.of(b.boom.latch).jumps for b in booms):
        return v, 0.0
    Ct = linearized(model, settings_, returnConstraintJacobian=True)[3]
    jac = np.asarray(Ct).T
    jac = jac[np.abs(jac).sum(axis=1) > 0]          # JointGeneric keeps rows for its free axes
    M = mass_matrix(model)
    return plastic_impact(M, jac, v, solve=splu(M).solve)
