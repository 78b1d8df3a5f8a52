"""Plane geometry of a boom's centre line: the root angle theta, the tip deflection w and the
root curvature, as pure functions of node positions and slopes (memo eqs A4-A5).

Every caller in models/ (the assembly's state reads, the run's crossing test, the outputs'
histories, a drive law's BoomState) computes them here; so may any other engine that knows
positions and slopes (the MuJoCo chain, in joint coordinates, has the root angle as a coordinate
and sums its segments' sines for w).  A function takes one state (floats) or a history (arrays along
the leading axis): a single state goes through ``math`` (exact axis-aligned frames: cos(pi/2) is
0, not 6e-17), a history through numpy's vectorised functions, which may differ from ``math`` in
the last bit (numpy's atan2 does), so each caller keeps the arithmetic it has always had.

Conventions: ``d`` is the boom's start direction carried by the hub (a unit vector in the world,
``turned(direction, hub_angle)``), ``sense`` +1 when the boom deploys counter-clockwise, -1
clockwise; theta is the angle from d to the root slope in that sense, e1 the root tangent, e2 =
rot90(e1) its normal, and w = (r_tip - r_root) . e2 in the sense that is positive when the tip
lags the root's rotation.
"""
from __future__ import annotations

import math

import numpy as np

_ROUND_OFF = 1e-15
"""|cos|, |sin| below which a single frame's component is taken as 0 (axis-aligned frames exact)."""


def _single(x) -> bool:
    return np.ndim(x) == 0


def _clean(x: float) -> float:
    """cos(pi/2) is 6e-17, not 0: round-off of that size is removed so that axis-aligned frames
    are exact (the memo's booms along +y, locking along +-x)."""
    return 0.0 if abs(x) < _ROUND_OFF else x


def rot90(d):
    """d turned by +90 degrees."""
    return (-d[1], d[0])


def turned(d, angle, sense: int = 1):
    """Unit vector d turned by ``angle`` (a float, or an array of angles) in ``sense`` (+1
    counter-clockwise)."""
    if _single(angle):
        c, s = _clean(math.cos(angle)), _clean(sense * math.sin(angle))
    else:
        c, s = np.cos(angle), sense * np.sin(angle)
    n = rot90(d)
    return (c * d[0] + s * n[0], c * d[1] + s * n[1])


def frame(d) -> np.ndarray:
    """3x3 rotation whose x axis is the unit vector d (plane rotation about z)."""
    return np.array([[d[0], -d[1], 0.0], [d[1], d[0], 0.0], [0.0, 0.0, 1.0]])


def root_angle(slope, d, sense: int):
    """theta: the angle from the carried start direction d to the root slope (sx, sy), in the
    boom's sense, in (-pi, pi] (atan2's; a run follows it continuously)."""
    sx, sy = slope
    y, x = d[0] * sy - d[1] * sx, d[0] * sx + d[1] * sy
    return sense * (math.atan2(y, x) if _single(x) else np.arctan2(y, x))


def root_rate(slope, slope_t, hub_rate, sense: int):
    """theta_dot: the rate of the root slope's angle, r' x r'_t / |r'|^2, less the hub's turning
    rate ``hub_rate``, in the boom's sense."""
    sx, sy = slope
    vx, vy = slope_t
    return sense * ((sx * vy - sy * vx) / (sx * sx + sy * sy) - hub_rate)


def tip_deflection(root, tip, e1, sense: int):
    """The memo's w (not over L): (r_tip - r_root) . e2, e2 = rot90(e1) the normal of the root
    tangent e1, positive when the tip lags behind the root's rotation (memo eqs A4-A5).  root,
    tip: positions (x, y) in any one frame of translation."""
    e2 = rot90(e1)
    return -sense * (e2[0] * (tip[0] - root[0]) + e2[1] * (tip[1] - root[1]))


def root_tangent(d, theta, sense: int):
    """e1, the root tangent of a boom at root angle theta from the carried start direction d."""
    return turned(d, theta, sense)


def _hermite(xi, h):
    """d/dx and d2/dx2 of the cubic Hermite shape functions (r0, h r0', r1, h r1') at xi in [0, 1]."""
    d1 = np.array([6 * xi**2 - 6 * xi, 1 - 4 * xi + 3 * xi**2, -6 * xi**2 + 6 * xi, -2 * xi + 3 * xi**2]) / h
    d2 = np.array([12 * xi - 6, -4 + 6 * xi, -12 * xi + 6, -2 + 6 * xi]) / h**2
    return d1, d2


def curvature(node0, node1, xi, h: float):
    """kappa = r' x r'' / |r'|^2 and |r'| of the cubic Hermite centre line of one element (the
    ANCF cable's; Exudyn's CurvatureLocal, checked to 1e-14 in tests/test_scenario.py) at points
    xi in [0, 1].  node0, node1: its nodes' (x, y, slope_x, slope_y), samples x 4; h: its length.
    Returns two arrays samples x points."""
    node0, node1 = np.atleast_2d(node0), np.atleast_2d(node1)
    P = np.stack([node0[:, :2], h * node0[:, 2:], node1[:, :2], h * node1[:, 2:]], axis=1)   # N x 4 x 2
    d1, d2 = _hermite(np.atleast_1d(xi), h)
    r1, r2 = np.tensordot(P, d1, axes=(1, 0)), np.tensordot(P, d2, axes=(1, 0))   # N x (x, y) x points
    n1 = np.hypot(r1[:, 0], r1[:, 1])
    return (r1[:, 0] * r2[:, 1] - r1[:, 1] * r2[:, 0]) / n1**2, n1


def root_curvature(node0, node1, h: float):
    """kappa(0), the curvature at the root of the first element (nodes node0, node1 as in
    ``curvature``): one value per sample; M_R = EI kappa(0) in the memo (with the boom's sign)."""
    return curvature(node0, node1, 0.0, h)[0][:, 0]
