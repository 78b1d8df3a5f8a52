"""Builder of the Exudyn model: booms of ANCF cable elements on a hub, root spring, latch.

Scaled units (``units``): L = 1, EI = 1, kbar = k, and the boom mass chosen so that
omega_p = 1 (memo eq 5), so Exudyn's time *is* tau and every length is already over L.

Geometry is the memo's (eqs A4-A5): boom A starts along +y and its root turns from +y towards
+x by theta, root tangent e1 = (sin th, cos th), transverse e2 = (-cos th, sin th).  The full
model adds boom B, the mirror image about the y axis (it opens towards -x).

Exudyn conventions used here (checked by tests/test_models.py):
- a ``MarkerNodeRigid`` on the root ``NodePoint2DSlope1`` has the orientation of the root slope,
  angle alpha = atan2(slope_y, slope_x) counter-clockwise from +x, so alpha = pi/2 - theta;
- ``ObjectConnectorTorsionalSpringDamper`` with offset 0 gives the moment -kbar alpha - c alpha_dot
  about +z, i.e. T = kbar (pi/2 - theta) - c theta_dot in the theta sense: the spring is preloaded
  by pi/2 at tau = 0 and neutral at lock-up, as in the memo.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (CoordinateConstraint, MarkerBodyRigid, MarkerNodeCoordinate,
                                  MarkerNodeRigid, NodePoint2DSlope1, NodePointGround,
                                  NodeRigidBody2D, ObjectANCFCable2D, ObjectConnectorTorsionalSpringDamper,
                                  ObjectGenericODE2, ObjectGround, ObjectJointGeneric, ObjectRigidBody2D,
                                  SensorBody, SensorNode, SensorObject)

from boomdeploy.case import Case, ParameterError

_RZ_PI = np.diag([-1.0, -1.0, 1.0])   # frame of boom B: its lock direction is -x


@dataclass(frozen=True)
class Units:
    """The scaled unit system of one case: L = EI = 1, omega_p = 1 (so t = tau)."""

    L: float
    EI: float
    kbar: float       # = k EI / L
    m_boom: float     # mbar_B, from omega_p^2 = kbar / ((mbar_T + mbar_B/3) L^2) = 1
    m_tip: float
    m_hub: float      # half hub mass mbar_R (inf: fixed hub)
    c: float          # root damper, zeta = c omega_p / (2 kbar)


def units(case: Case) -> Units:
    m_boom = case.k / case.H1
    return Units(L=1.0, EI=1.0, kbar=case.k, m_boom=m_boom, m_tip=case.m_T * m_boom,
                 m_hub=case.m_R * m_boom, c=2.0 * case.zeta * case.k)


@dataclass(frozen=True)
class Latch:
    """What happens at theta = pi/2.

    stiffness None: a rigid lock (a constraint on the root tangent) with a perfectly plastic
    impact: the velocities jump to the M-orthogonal projection onto the locked constraints, so the
    momentum of every motion the lock allows is kept and only the root's relative rotation rate
    is stopped.  A finite stiffness instead: a compliant latch, a torsional spring-damper
    (stiffness, damping in units EI/L and EI/L * tau) engaged at lock-up with no jump.
    """

    stiffness: float | None = None
    damping: float = 0.0

    @property
    def rigid(self) -> bool:
        return self.stiffness is None


@dataclass(frozen=True)
class Spec:
    """Everything the builder needs; ``spec(case, ...)`` makes one from a case.

    spring_law: None for the memo's linear spring-damper (Exudyn's C++ connector), else a
    function T(theta, theta_dot) -> moment in the theta sense, called by Exudyn inside every
    Newton iteration (slower; for user scenarios).
    """

    units: Units
    n_el: int = 16
    axial_factor: float = 1e5          # EA L^2 / EI; spec() sets axial_factor_for(k) (inextensible)
    full: bool = False                 # two booms on one free hub (else the symmetric half)
    hub_radius: float = 0.1            # only sets the full model's hub inertia m r^2 / 2
    spring_law: Callable[[float, float], float] | None = None
    latch: Latch = field(default_factory=Latch)


AXIAL_STRAIN = 3e-6
"""Target of the centrifugal axial strain, which scales as m_B theta'^2 L / EA ~ k / axial_factor
in these units (m_B = k/H1, EI = 1): measured, tau_D at k = 100 is 0.6996 with EA L^2/EI = 1e5,
0.8019 with 1e6, 0.8047 with 1e7 and 0.8044 with 1e8 (n_el 64-128, zeta = 0.02), and at k = 30,
0.5154, 0.5120, 0.5140, 0.5140; with axial_factor = k / AXIAL_STRAIN the answers move by < 5e-4
when it grows 10x (docs/models.md, "Axial stiffness")."""
AXIAL_MIN = 1e3
"""Floor of axial_factor: at EA L^2/EI = 1e2 the cable no longer converges (measured: Newton fails
at k = 1e-7 and 1e-8), at 1e3 it agrees with 1e5 within 3e-5 in tau_D and w_lock at k = 0.01."""


def axial_factor_for(k: float) -> float:
    """EA L^2 / EI for stiffness parameter k: the same small axial strain at every k, so the
    boom is inextensible where k is large and the axial terms' round-off (~ EA) stays far below
    the driving torque k pi/2 where k is small (see run.residual_floor)."""
    return max(AXIAL_MIN, k / AXIAL_STRAIN)


def spec(case: Case, **options) -> Spec:
    """A Spec for ``case``; options are Spec fields (m_tip etc. can be changed via units);
    axial_factor None or absent: axial_factor_for(case.k)."""
    unknown = set(options) - (set(Spec.__dataclass_fields__) - {"units"})
    if unknown:
        raise ParameterError(f"unknown option(s) {sorted(unknown)}")
    if options.get("axial_factor") is None:
        options["axial_factor"] = axial_factor_for(case.k)
    s = Spec(units=units(case), **options)
    check(s)
    return s


def check(s: Spec) -> None:
    """Validate a Spec; the message names the parameter."""
    if isinstance(s.n_el, bool) or not isinstance(s.n_el, (int, np.integer)) or s.n_el < 1:
        raise ParameterError(f"n_el must be an integer >= 1, got {s.n_el!r}")
    if not (isinstance(s.axial_factor, (int, float)) and math.isfinite(s.axial_factor)
            and s.axial_factor >= 1.0):
        raise ParameterError(f"axial_factor must be a finite number >= 1, got {s.axial_factor!r}")
    if not (isinstance(s.hub_radius, (int, float)) and s.hub_radius > 0):
        raise ParameterError(f"hub_radius must be > 0, got {s.hub_radius!r}")
    if s.spring_law is not None and not callable(s.spring_law):
        raise ParameterError("spring_law must be None or a function T(theta, theta_dot)")
    if not isinstance(s.latch, Latch):
        raise ParameterError(f"latch must be a Latch, got {s.latch!r}")
    if s.latch.stiffness is not None and not s.latch.stiffness > 0:
        raise ParameterError(f"latch stiffness must be > 0 or None, got {s.latch.stiffness!r}")
    if not s.latch.damping >= 0:
        raise ParameterError(f"latch damping must be >= 0, got {s.latch.damping!r}")


@dataclass
class Boom:
    """Item numbers of one boom in the Exudyn system; ``side`` +1 opens to +x, -1 to -x."""

    side: int
    nodes: list
    elements: list
    spring: int
    lock: int            # JointGeneric on the root rotation (rigid latch) or spring-damper
    root_marker: int
    sensors: dict        # name -> sensor number (stored internally, every step)


@dataclass
class Model:
    """An assembled Exudyn system plus the item numbers the runner reads."""

    spec: Spec
    SC: object
    mbs: object
    booms: list
    hub_node: int | None     # None: fixed hub (ground)
    hub_y_index: int | None  # index of the hub's y in the ODE2 vector

    @property
    def boom(self) -> Boom:
        return self.booms[0]

    def coordinates(self, configuration=exu.ConfigurationType.Current):
        sd = self.mbs.systemData
        return (sd.GetODE2Coordinates(configuration=configuration),
                sd.GetODE2Coordinates_t(configuration=configuration))

    def set_initial(self, q, v) -> None:
        """Start state of the next solve; also the current one, where Exudyn linearizes."""
        sd = self.mbs.systemData
        for c in (exu.ConfigurationType.Initial, exu.ConfigurationType.Current):
            sd.SetODE2Coordinates(q, configuration=c)
            sd.SetODE2Coordinates_t(v, configuration=c)

    def node_indices(self, node: int) -> np.ndarray:
        return np.asarray(self.mbs.systemData.GetNodeLTGODE2(node))

    def outputs(self, q, v):
        """theta, dtheta/dtau, v/L, w/L of boom A from ODE2 coordinates q and velocities v."""
        b = self.boom
        i0, it = self.node_indices(b.nodes[0]), self.node_indices(b.nodes[-1])
        return kinematics(b.side, q[i0], v[i0], q[it], self.spec.units.L)

    def set_deployed(self, locked: bool) -> None:
        """Switch between the deployment (spring on, lock off) and locked configurations."""
        for b in self.booms:
            self.mbs.SetObjectParameter(b.spring, "activeConnector", not locked)
            self.mbs.SetObjectParameter(b.lock, "activeConnector", locked)


def kinematics(side, q_root, v_root, q_tip, L):
    """Memo outputs from the root and tip node coordinates of one boom (reference along +y).

    theta = atan2(side sx, sy); dtheta/dtau from the slope rates; v = root y displacement;
    w = (r_tip - r_root) . e2(theta), e2 = (-side cos th, sin th) (memo eq A4-A5 with s = 1).
    """
    sx, sy = q_root[2], 1.0 + q_root[3]
    theta = math.atan2(side * sx, sy)
    theta_dot = side * (sy * v_root[2] - sx * v_root[3]) / (sx * sx + sy * sy)
    dx = q_tip[0] - q_root[0]
    dy = L + q_tip[1] - q_root[1]
    w = -side * math.cos(theta) * dx + math.sin(theta) * dy
    return theta, theta_dot, q_root[1] / L, w / L


def build_model(s: Spec) -> Model:
    """Assemble the half (or full) model of Spec ``s`` in the undeformed start state."""
    check(s)
    u = s.units
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ground = mbs.AddObject(ObjectGround())
    ground_node = mbs.AddNode(NodePointGround())
    ground_coord = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0))

    def fix(marker):
        mbs.AddObject(CoordinateConstraint(markerNumbers=[ground_coord, marker]))

    if math.isinf(u.m_hub):
        hub_node = None
        hub_coords = [ground_coord, ground_coord]
        hub_rigid = mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground))
    else:
        # The full model carries both half hubs; its hub is free in x, y and rotation.
        m_hub = 2.0 * u.m_hub if s.full else u.m_hub
        hub_node = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[0.0, 0.0, 0.0]))
        mbs.AddObject(ObjectRigidBody2D(nodeNumber=hub_node, mass=m_hub,
                                        inertia=0.5 * m_hub * (s.hub_radius * u.L) ** 2))
        hub_coords = [mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=hub_node, coordinate=c))
                      for c in (0, 1)]
        hub_rigid = mbs.AddMarker(MarkerNodeRigid(nodeNumber=hub_node))
        if not s.full:   # the symmetric half: hub guided along y (memo fig 1b)
            fix(hub_coords[0])
            fix(mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=hub_node, coordinate=2)))

    booms = [_add_boom(mbs, s, side, hub_coords, hub_rigid) for side in ((1, -1) if s.full else (1,))]
    mbs.Assemble()
    hub_y = None if hub_node is None else int(mbs.systemData.GetNodeLTGODE2(hub_node)[1])
    model = Model(spec=s, SC=SC, mbs=mbs, booms=booms, hub_node=hub_node, hub_y_index=hub_y)
    return model


def _add_boom(mbs, s: Spec, side: int, hub_coords, hub_rigid) -> Boom:
    u = s.units
    h = u.L / s.n_el
    nodes = [mbs.AddNode(NodePoint2DSlope1(referenceCoordinates=[0.0, i * h, 0.0, 1.0]))
             for i in range(s.n_el + 1)]
    elements = [mbs.AddObject(ObjectANCFCable2D(
        nodeNumbers=[nodes[i], nodes[i + 1]], length=h, massPerLength=u.m_boom / u.L,
        bendingStiffness=u.EI, axialStiffness=s.axial_factor * u.EI / u.L**2))
        for i in range(s.n_el)]
    if u.m_tip > 0:   # point mass on the tip node's position coordinates (constant mass matrix)
        M = np.diag([u.m_tip, u.m_tip, 0.0, 0.0])
        mbs.AddObject(ObjectGenericODE2(nodeNumbers=[nodes[-1]], massMatrix=M,
                                        stiffnessMatrix=np.zeros((4, 4)), dampingMatrix=np.zeros((4, 4))))
    for c in (0, 1):  # the root pin
        root_c = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=nodes[0], coordinate=c))
        mbs.AddObject(CoordinateConstraint(markerNumbers=[hub_coords[c], root_c]))
    root = mbs.AddMarker(MarkerNodeRigid(nodeNumber=nodes[0]))
    frame = np.eye(3) if side == 1 else _RZ_PI
    spring = mbs.AddObject(ObjectConnectorTorsionalSpringDamper(
        markerNumbers=[hub_rigid, root], rotationMarker0=frame, stiffness=u.kbar, damping=u.c,
        **_spring_law(s.spring_law, side)))
    if s.latch.rigid:
        lock = mbs.AddObject(ObjectJointGeneric(markerNumbers=[hub_rigid, root], rotationMarker0=frame,
                                                constrainedAxes=[0, 0, 0, 0, 0, 1], activeConnector=False))
    else:
        lock = mbs.AddObject(ObjectConnectorTorsionalSpringDamper(
            markerNumbers=[hub_rigid, root], rotationMarker0=frame, stiffness=s.latch.stiffness,
            damping=s.latch.damping, activeConnector=False))
    def sensor(**kw):
        return mbs.AddSensor(kw.pop("item")(storeInternal=True, writeToFile=False, **kw))

    Out = exu.OutputVariableType
    sensors = {"root": sensor(item=SensorNode, nodeNumber=nodes[0], outputVariableType=Out.Coordinates),
               "root_t": sensor(item=SensorNode, nodeNumber=nodes[0], outputVariableType=Out.Coordinates_t),
               "tip": sensor(item=SensorNode, nodeNumber=nodes[-1], outputVariableType=Out.Coordinates),
               "curvature": sensor(item=SensorBody, bodyNumber=elements[0], localPosition=[0.0, 0.0, 0.0],
                                   outputVariableType=Out.CurvatureLocal),
               "lock": sensor(item=SensorObject, objectNumber=lock,
                              outputVariableType=Out.TorqueLocal)}
    return Boom(side=side, nodes=nodes, elements=elements, spring=spring, lock=lock, root_marker=root,
                sensors=sensors)


def _spring_law(law, side):
    """A user spring law T(theta, theta_dot) as Exudyn's torque user function (Python, slow)."""
    if law is None:
        return {}

    def torque(mbs, t, itemIndex, rotation, angularVelocity, stiffness, damping, offset):
        # Exudyn's relative angle is side * (pi/2 - theta); it expects the restoring torque
        # stiffness * angle + damping * rate, which is side * T(theta, theta_dot).
        theta, theta_dot = math.pi / 2 - side * rotation, -side * angularVelocity
        return side * float(law(theta, theta_dot))

    return {"springTorqueUserFunction": torque}
