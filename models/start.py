"""The start of a run: the state at t = 0 (booms straight and at rest relative to the hub) and
the start accelerations from rest (the rigid-boom part of the consistent ones).
"""
from __future__ import annotations

import exudyn as exu
import numpy as np

from . import assembly as A
from . import geometry as G
from . import hubs as HK
from .solver import mass_matrix

def rigid_modes(model: A.Model) -> list:
    """Motions of the whole system as one rigid body that the hub allows, at the start state
    (hub at the origin): x and y translations and the rotation about the hub's reference point
    for a free hub, the translation along the guide for a guided hub, none for a fixed or
    prescribed one (hubs.HubKind.rigid_modes)."""
    hub = model.scenario.hub
    if model.hub_node is None:
        return []
    n = model.mbs.systemData.ODE2Size()
    ux, uy, ur = np.zeros(n), np.zeros(n), np.zeros(n)
    i = model.node_indices(model.hub_node)
    ux[i[0]], uy[i[1]], ur[i[2]] = 1.0, 1.0, 1.0
    for b in model.booms:
        for node, r in zip(b.nodes, b.refs):
            j = model.node_indices(node)
            ux[j[0]], uy[j[1]] = 1.0, 1.0
            ur[j] = [-r[1], r[0], -r[3], r[2]]
    return HK.of(hub).rigid_modes(hub, ux, uy, ur)


def set_pendulum_start_acceleration(model: A.Model) -> None:
    """Start accelerations from rest: the rigid-boom part of the consistent ones.

    The consistent a_0 = M^-1 F is singular at the root on fine meshes (see ``solver.settings``), zero
    a_0 instead makes generalized-alpha's first step miss the pendulum's acceleration, a time
    shift O(dtau) of the whole deployment.  So a_0 = U (U^T M U)^-1 U^T F, the Galerkin projection
    of M a = F onto the columns of U: the rigid rotation of each deploying boom about its root
    (nodes: d/dtheta of the straight boom's positions and slope; U^T F is its drive's torque at
    rest) and the rigid motions of the whole system that the hub allows (U^T F = 0: the drives
    are internal), so that a_0 carries no momentum the forces do not give (zero in the flexible
    modes).  In the memo's symmetric cases the latter decouple from the booms' rotations.
    """
    booms = [b for b in model.booms if not b.boom.clamped]
    if not booms:
        return
    sd = model.mbs.systemData
    M = mass_matrix(model)
    columns, F = [], []
    for b in booms:
        u = np.zeros(sd.ODE2Size())
        h = b.boom.length / b.boom.n_el
        n = G.rot90(b.dref)
        t = (b.sense * n[0], b.sense * n[1])   # d/dtheta of the direction
        for i, node in enumerate(b.nodes):
            u[model.node_indices(node)] = [i * h * t[0], i * h * t[1], t[0], t[1]]
        columns.append(u)
        F.append(b.boom.drive_torque(0.0, 0.0, 0.0))   # at rest: straight, theta = 0
    for u in rigid_modes(model):
        columns.append(u)
        F.append(0.0)
    U = np.array(columns).T
    a0 = U @ np.linalg.solve(U.T @ (M @ U), np.array(F))
    for c in (exu.ConfigurationType.Initial, exu.ConfigurationType.Current):
        sd.SetODE2Coordinates_tt(a0.tolist(), configuration=c)


def start_state(model: A.Model):
    """(q, v) at t = 0: booms straight and at rest relative to the hub, the hub at its start pose
    (a prescribed hub: the functions' values and rates)."""
    n = model.mbs.systemData.ODE2Size()
    q, v = np.zeros(n), np.zeros(n)
    if model.hub_node is None:
        return q, v
    pose, rate = HK.start_pose(model.scenario.hub)
    q[model.node_indices(model.hub_node)] = pose
    v[model.node_indices(model.hub_node)] = rate
    for b in model.booms:   # rigid motion with the hub: v = v_hub + omega x (r - r_hub)
        for node, ref in zip(b.nodes, b.refs):
            rx, ry = ref[0] - pose[0], ref[1] - pose[1]
            v[model.node_indices(node)] = [rate[0] - rate[2] * ry, rate[1] + rate[2] * rx,
                                           -rate[2] * ref[3], rate[2] * ref[2]]
    return q, v
