"""Assembly of a Scenario (boomdeploy.scenario) into an Exudyn system.

Each boom = ``n_el`` ``ObjectANCFCable2D`` elements along its start direction, a point mass and
rotary inertia on the tip node, a pin to the hub, its root drive and its latch (both connectors
between a hub marker framed on the boom's lock direction and the root node's rigid marker).

Exudyn conventions used here (checked by tests/test_models.py and tests/test_scenario.py):
- a ``MarkerNodeRigid`` on a ``NodePoint2DSlope1`` has the orientation of the slope vector,
  angle atan2(slope_y, slope_x);
- ``ObjectConnectorTorsionalSpringDamper`` from a hub marker whose frame (``localHT``) is the
  boom's lock direction in the hub frame measures alpha, the root slope's angle from the lock
  direction (continuously: a ``NodeGenericData`` of its own), and applies the moment
  -stiffness (alpha - offset) - damping alpha_dot about +z to the root.  With theta =
  lock_angle + sense alpha, the spring T = kbar (neutral - theta) - c theta_dot in the theta
  sense is offset = sense (neutral - lock_angle); a user torque function returns
  -sense T(theta, theta_dot, t);
- ``CoordinateConstraint`` holds factor1 q_m1 - q_m0 = offset(t).
- the tip's rotary inertia J is a constant mass J on both tip slope coordinates: the kinetic
  energy J |slope'|^2 / 2 is J phi'^2 / 2 while the slope keeps unit length (an inextensible
  cable: its axial strain is ~1e-6, models.build.AXIAL_STRAIN).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (CartesianSpringDamper, CoordinateConstraint, MarkerBodyPosition, MarkerBodyRigid, MarkerNodeCoordinate,
                                  MarkerNodePosition, MarkerNodeRigid, NodeGenericData, NodePoint2DSlope1, NodePointGround,
                                  NodeRigidBody2D, ObjectANCFCable2D, ObjectConnectorTorsionalSpringDamper,
                                  ObjectGenericODE2, ObjectGround, ObjectJointRevolute2D,
                                  ObjectRigidBody2D, SensorBody, SensorNode, SensorObject)

from ..case import ParameterError
from .. import scenario as S

from . import geometry as G
from . import hubs as HK
from . import latches as LK
from .geometry import rot90  # noqa: F401  deprecated alias, issue 23 (its home is models.geometry)
from .hubs import HubMotion, start_pose  # noqa: F401  (their home is models.hubs)
from .geometry import frame, turned

DEFAULT_AXIAL_FACTOR = 1e5
"""EA L^2 / EI of a boom whose EA is not given (an axial strain ~1e-5 of the bending scale)."""

def axial_stiffness(b: S.Boom) -> float:
    """EA of boom b: its own, or DEFAULT_AXIAL_FACTOR EI / L^2."""
    return b.EA if b.EA is not None else DEFAULT_AXIAL_FACTOR * b.EI / b.length**2


def pin_stiffness(b: S.Boom, explicit: bool) -> float | None:
    """The root pin's isotropic spring stiffness when the solver solves no constraints (Solver
    method 'verlet'), else None (a joint).  EA n_el / L, one element's axial stiffness: the pin
    stretches as little as an element does (axial strain ~1e-6 in the memo's runs, build.AXIAL_STRAIN)
    and adds no frequency above the cable's own axial ones, which already bound the stable step."""
    return axial_stiffness(b) * b.n_el / b.length if explicit else None


class LawCall:
    """A root drive computed in Python (torque, law, stop) as Exudyn's torque user function.
    Exudyn turns an exception raised in a user function into a failed solve; so the law's own
    error (a ParameterError naming the law) is kept in ``error`` and raised by the runner once
    Exudyn returns.  A law that reads the boom's state gets it from the current configuration
    (the Newton iterate), computed by ``boom_state`` once ``items`` is set."""

    def __init__(self, drive, lock_angle: float, sense: int):
        self.drive, self.lock_angle, self.sense, self.error = drive, lock_angle, sense, None
        self.items = None
        self.with_state = isinstance(drive, S.LawDrive) and drive.uses_state

    def __call__(self, mbs, t, itemIndex, rotation, angularVelocity, stiffness, damping, offset):
        theta, theta_dot = self.lock_angle + self.sense * rotation, self.sense * angularVelocity
        try:
            state = S.REST
            if self.with_state:
                sd = mbs.systemData
                cur = exu.ConfigurationType.Current
                state = boom_state(self.items, sd.GetODE2Coordinates(configuration=cur),
                                   sd.GetODE2Coordinates_t(configuration=cur))
            return -self.sense * self.drive.torque_at(theta, theta_dot, t, state, self.lock_angle)
        except ParameterError as err:
            self.error = self.error or err
            raise


def boom_state(b: "BoomItems", q, v) -> S.BoomState:
    """The BoomState of boom b at coordinates q and rates v (displacements from the reference):
    w and w_dot from the root and tip nodes (geometry.tip_deflection, e1 the root slope's
    direction), M_root = -sense EI kappa(0) (geometry.root_curvature)."""
    i0, i1, it = b.ltg[0], b.ltg[1], b.ltg[-1]
    R0, R1, RT = b.refs[0], b.refs[1], b.refs[-1]
    x0, y0, sx, sy = (R0[k] + q[i0[k]] for k in range(4))
    tip = (RT[0] + q[it[0]], RT[1] + q[it[1]])
    vd = (v[it[0]] - v[i0[0]], v[it[1]] - v[i0[1]])
    vsx, vsy = v[i0[2]], v[i0[3]]
    n2 = sx * sx + sy * sy
    n = math.sqrt(n2)
    e1 = (sx / n, sy / n)
    phi_dot = (sx * vsy - sy * vsx) / n2          # rate of the root slope's angle
    w = G.tip_deflection((x0, y0), tip, e1, b.sense)
    dx, dy = tip[0] - x0, tip[1] - y0
    # w_dot: d/dt of w = -sense e2 . (r_tip - r_root), with e2' = -phi' e1
    w_dot = -b.sense * (-e1[1] * vd[0] + e1[0] * vd[1] - phi_dot * (e1[0] * dx + e1[1] * dy))
    node0 = [x0, y0, sx, sy]
    node1 = [R1[k] + q[i1[k]] for k in range(4)]
    M_root = -b.sense * b.boom.EI * float(G.root_curvature(node0, node1, b.boom.length / b.boom.n_el)[0])
    return S.BoomState(w=w, w_dot=w_dot, M_root=M_root)


@dataclass
class BoomItems:
    """Item numbers and geometry of one boom in the Exudyn system."""

    index: int
    boom: S.Boom
    direction: tuple      # start direction in the hub frame (unit)
    lock_direction: tuple # direction at lock-up in the hub frame (unit)
    nodes: list
    elements: list
    drives: list          # drive connectors (one per drive but NoDrive)
    lock: int | None      # latch object (None: NoLatch)
    laws: list            # the LawCalls of the drives computed in Python
    refs: list            # reference coordinates of the nodes (x, y, slope_x, slope_y)
    dref: tuple           # direction of the reference configuration (world)
    sensors: dict         # name -> sensor number (stored internally, every step of a solve)
    ltg: list = None      # ODE2 indices of each node (x, y, slope_x, slope_y), set after Assemble

    @property
    def sense(self) -> int:
        return self.boom.sense


def root_angle(b: BoomItems, root, root_t, hub, hub_t):
    """theta and theta_dot of boom b relative to the hub (geometry.root_angle, root_rate), from
    the root node's coordinates and rates (displacements from the reference) and the hub's
    (x, y, angle) and rates."""
    slope = (b.refs[0][2] + root[2], b.refs[0][3] + root[3])
    return (G.root_angle(slope, turned(b.direction, hub[2]), b.sense),
            G.root_rate(slope, (root_t[2], root_t[3]), hub_t[2], b.sense))


def tip_deflection(b: BoomItems, root, tip, theta, hub) -> float:
    """The memo's w of boom b (not over L, geometry.tip_deflection) from the root and tip nodes'
    displacements, at root angle theta and hub pose ``hub``."""
    L = b.boom.length
    e1 = G.root_tangent(turned(b.direction, hub[2]), theta, b.sense)
    return G.tip_deflection((root[0], root[1]), (L * b.dref[0] + tip[0], L * b.dref[1] + tip[1]), e1, b.sense)


@dataclass
class Model:
    """An assembled Exudyn system plus the item numbers the runner reads.  ``spec``: the memo's
    builder Spec it came from (models.build), None for other scenarios."""

    scenario: S.Scenario
    SC: object
    mbs: object
    booms: list
    hub_node: int | None     # None: fixed hub (ground)
    hub_sensors: dict        # "pose", "rate" -> sensor numbers (empty for a fixed hub)
    angles0: np.ndarray      # the connectors' continuous angles at the start (Exudyn's data coordinates)
    spec: object = None
    hub_motion: tuple = ()   # a prescribed hub's HubMotion per coordinate (x, y, angle)

    @property
    def boom(self) -> BoomItems:
        return self.booms[0]

    @property
    def hub_y_index(self) -> int | None:
        return None if self.hub_node is None else int(self.node_indices(self.hub_node)[1])

    def coordinates(self, configuration=exu.ConfigurationType.Current):
        sd = self.mbs.systemData
        return (sd.GetODE2Coordinates(configuration=configuration),
                sd.GetODE2Coordinates_t(configuration=configuration))

    def set_initial(self, q, v, fresh: bool = False) -> None:
        """Start state of the next solve; also the current one, where Exudyn linearizes.  The
        connectors' continuous angles (data coordinates) go on from the last solve's, which lies
        within two steps of every state a run restarts from (they need only be within pi);
        ``fresh``: a run's start, from their start values."""
        sd = self.mbs.systemData
        data = self.angles0 if fresh else sd.GetDataCoordinates(configuration=exu.ConfigurationType.Current)
        for c in (exu.ConfigurationType.Initial, exu.ConfigurationType.Current):
            sd.SetODE2Coordinates(q, configuration=c)
            sd.SetODE2Coordinates_t(v, configuration=c)
            sd.SetDataCoordinates(data, configuration=c)

    def node_indices(self, node: int) -> np.ndarray:
        return np.asarray(self.mbs.systemData.GetNodeLTGODE2(node))

    def hub_pose(self, q, v):
        """(x, y, angle) of the hub and their rates (zeros for a fixed hub)."""
        if self.hub_node is None:
            return np.zeros(3), np.zeros(3)
        i = self.node_indices(self.hub_node)
        return np.asarray(q)[i], np.asarray(v)[i]

    def root_angle(self, b: BoomItems, q, v):
        """theta and theta_dot of boom b relative to the hub (see ``root_angle``)."""
        i = self.node_indices(b.nodes[0])
        hub, hub_t = self.hub_pose(q, v)
        return root_angle(b, np.asarray(q)[i], np.asarray(v)[i], hub, hub_t)

    def tip_deflection(self, b: BoomItems, q, theta: float) -> float:
        i0, it = self.node_indices(b.nodes[0]), self.node_indices(b.nodes[-1])
        return tip_deflection(b, np.asarray(q)[i0], np.asarray(q)[it], theta, self.hub_pose(q, q)[0])

    def outputs(self, q, v):
        """The memo's outputs of boom A: theta, dtheta/dtau, v/L (the root's y displacement), w/L."""
        b = self.boom
        theta, theta_dot = self.root_angle(b, q, v)
        i0 = self.node_indices(b.nodes[0])
        L = b.boom.length
        return theta, theta_dot, q[i0[1]] / L, self.tip_deflection(b, q, theta) / L

    def set_locked(self, b: BoomItems, locked: bool) -> None:
        """Boom b deploying (drive on, latch off) or locked (latch on; drive off unless NoLatch)."""
        if b.lock is not None:
            self.mbs.SetObjectParameter(b.lock, "activeConnector", locked)
        for drive in b.drives:
            self.mbs.SetObjectParameter(drive, "activeConnector", not locked or LK.of(b.boom.latch).keeps_drive)

    def set_deployed(self, locked: bool) -> None:
        for b in self.booms:
            self.set_locked(b, locked or b.boom.clamped)

    def law_error(self) -> ParameterError | None:
        """The first error a drive law or a prescribed hub motion raised inside Exudyn (None: none)."""
        for law in (*self.hub_motion, *(law for b in self.booms for law in b.laws)):
            if law.error is not None:
                return law.error
        return None


def assemble(sc: S.Scenario, spec=None) -> Model:
    """The Exudyn system of scenario ``sc`` in its start configuration (booms straight, at rest
    relative to the hub)."""
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ground = mbs.AddObject(ObjectGround())
    ground_node = mbs.AddNode(NodePointGround())
    ground_coord = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0))
    hub = sc.hub
    kind = HK.of(hub)
    body = kind.body(hub, sc)
    if body is None:            # the ground
        hub_node, hub_body, hub_coords, hub_motion = None, ground, [ground_coord, ground_coord], ()
    else:
        hub_node = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[0.0, 0.0, 0.0]))
        hub_body = mbs.AddObject(ObjectRigidBody2D(nodeNumber=hub_node, mass=body[0], inertia=body[1]))
        hub_coords = [mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=hub_node, coordinate=c)) for c in (0, 1, 2)]
        hub_motion = kind.constrain(hub, HK.Coordinates(mbs, ground_coord, hub_coords))
    start = kind.start(hub)
    booms = [_add_boom(mbs, i, b, start, hub, hub_body, hub_coords, ground, sc.solver.explicit)
             for i, b in enumerate(sc.booms)]
    hub_sensors = {} if hub_node is None else {
        name: _sensor(mbs, SensorNode, nodeNumber=hub_node, outputVariableType=o)
        for name, o in (("pose", exu.OutputVariableType.Coordinates), ("rate", exu.OutputVariableType.Coordinates_t))}
    mbs.Assemble()
    for b in booms:
        b.ltg = [np.asarray(mbs.systemData.GetNodeLTGODE2(n)) for n in b.nodes]
    return Model(scenario=sc, SC=SC, mbs=mbs, booms=booms, hub_node=hub_node, hub_sensors=hub_sensors, spec=spec,
                 hub_motion=hub_motion, angles0=np.array(mbs.systemData.GetDataCoordinates(
                     configuration=exu.ConfigurationType.Initial)))


def _sensor(mbs, item, **kw):
    return mbs.AddSensor(item(storeInternal=True, writeToFile=False, **kw))


def _angle_node(mbs, b: S.Boom) -> int:
    """A NodeGenericData that lets a torsional connector of boom b measure alpha continuously,
    from its start value -sense lock_angle (theta = 0): alone, Exudyn wraps alpha to (-pi, pi]
    about the lock direction, and the torque of a boom turned beyond lock_angle -+ pi jumped by
    2 pi k (a spring relaxed at -1 rad sent the boom spinning to theta = -35)."""
    return mbs.AddNode(NodeGenericData(initialCoordinates=[-b.sense * b.lock_angle], numberOfDataCoordinates=1))


def latch_moment(b: BoomItems, torque):
    """The moment boom b's latch applies to its root, in the sense of theta (M_root's sign), from
    the latch sensor's TorqueLocal: for the rigid latch's joint that is its reaction on the root,
    for a spring latch's connector the torque k alpha + c alpha' that enters the root's equations
    with a minus sign (ODE2 left-hand side).  Arrays too."""
    return LK.of(b.boom.latch).moment_sign * b.sense * np.asarray(torque)


def _add_boom(mbs, index, b: S.Boom, start, hub, hub_body, hub_coords, ground, explicit) -> BoomItems:
    (x0, y0, phi0), _ = start
    d = b.direction
    dw = turned(d, phi0)                      # start direction in the world
    rw = turned(b.root, phi0) if any(b.root) else (0.0, 0.0)
    h = b.length / b.n_el
    refs = [[x0 + rw[0] + i * h * dw[0], y0 + rw[1] + i * h * dw[1], dw[0], dw[1]] for i in range(b.n_el + 1)]
    nodes = [mbs.AddNode(NodePoint2DSlope1(referenceCoordinates=r)) for r in refs]
    EA = axial_stiffness(b)
    elements = [mbs.AddObject(ObjectANCFCable2D(
        nodeNumbers=[nodes[i], nodes[i + 1]], length=h, massPerLength=b.mass_per_length,
        bendingStiffness=b.EI, axialStiffness=EA)) for i in range(b.n_el)]
    if b.tip_mass > 0 or b.tip_inertia > 0:   # constant mass matrix on the tip node (module docstring)
        M = np.diag([b.tip_mass, b.tip_mass, b.tip_inertia, b.tip_inertia])
        mbs.AddObject(ObjectGenericODE2(nodeNumbers=[nodes[-1]], massMatrix=M,
                                        stiffnessMatrix=np.zeros((4, 4)), dampingMatrix=np.zeros((4, 4))))
    turns = HK.of(hub).turns
    k_pin = pin_stiffness(b, explicit)
    if k_pin is not None:       # verlet solves no constraints: a stiff isotropic spring
        mbs.AddObject(CartesianSpringDamper(markerNumbers=[
            mbs.AddMarker(MarkerBodyPosition(bodyNumber=hub_body, localPosition=[b.root[0], b.root[1], 0.0])),
            mbs.AddMarker(MarkerNodePosition(nodeNumber=nodes[0]))], stiffness=[k_pin, k_pin, 0.0], damping=[0.0] * 3))
    elif turns and any(b.root):   # a root off the reference point of a turning hub: a revolute joint
        mbs.AddObject(ObjectJointRevolute2D(markerNumbers=[
            mbs.AddMarker(MarkerBodyPosition(bodyNumber=hub_body, localPosition=[b.root[0], b.root[1], 0.0])),
            mbs.AddMarker(MarkerNodePosition(nodeNumber=nodes[0]))]))
    else:                       # the root moves with the hub's coordinates: pinned coordinate-wise
        for c in (0, 1):
            root_c = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nodes[0], coordinate=c))
            mbs.AddObject(CoordinateConstraint(markerNumbers=[hub_coords[c], root_c]))
    root = mbs.AddMarker(MarkerNodeRigid(nodeNumber=nodes[0]))
    lock_dir = turned(d, b.lock_angle, b.sense)
    # the lock direction as a frame on the hub: the drives' and the latch's marker 0 (Exudyn 1.12.244
    # deprecates the connectors' rotationMarker0 for a marker with this localHT)
    lock_frame = mbs.AddMarker(MarkerBodyRigid(bodyNumber=hub_body, localHT=exu.HT(rotation=frame(lock_dir),
                                                                                translation=[0.0, 0.0, 0.0])))
    drives, laws = [], []
    for dr in b.drives:
        if isinstance(dr, S.SpringDrive):   # Exudyn's C++ connector
            drives.append(mbs.AddObject(ObjectConnectorTorsionalSpringDamper(
                markerNumbers=[lock_frame, root], nodeNumber=_angle_node(mbs, b), stiffness=dr.stiffness,
                damping=dr.damping, offset=b.sense * (dr.relaxed(b.lock_angle) - b.lock_angle))))
        elif not isinstance(dr, S.NoDrive):  # torque, law, stop: the drive's torque_at in Python
            laws.append(LawCall(dr, b.lock_angle, b.sense))
            drives.append(mbs.AddObject(ObjectConnectorTorsionalSpringDamper(
                markerNumbers=[lock_frame, root], nodeNumber=_angle_node(mbs, b), stiffness=0.0, damping=0.0,
                springTorqueUserFunction=laws[-1])))
    lock = LK.of(b.latch).add(b.latch, mbs, [lock_frame, root], lambda: _angle_node(mbs, b))
    Out = exu.OutputVariableType
    sensors = {"root": _sensor(mbs, SensorNode, nodeNumber=nodes[0], outputVariableType=Out.Coordinates),
               "root_t": _sensor(mbs, SensorNode, nodeNumber=nodes[0], outputVariableType=Out.Coordinates_t),
               "tip": _sensor(mbs, SensorNode, nodeNumber=nodes[-1], outputVariableType=Out.Coordinates),
               "curvature": _sensor(mbs, SensorBody, bodyNumber=elements[0], localPosition=[0.0, 0.0, 0.0],
                                    outputVariableType=Out.CurvatureLocal)}
    if lock is not None:
        sensors["lock"] = _sensor(mbs, SensorObject, objectNumber=lock, outputVariableType=Out.TorqueLocal)
    items = BoomItems(index=index, boom=b, direction=d, lock_direction=lock_dir, nodes=nodes, elements=elements,
                      drives=drives, lock=lock, laws=laws, refs=refs, dref=dw, sensors=sensors)
    for law in laws:
        law.items = items
    return items
