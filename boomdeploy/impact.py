"""The rigid latch's perfectly plastic impact, for every engine: what locking does to the
velocities of a discretised system at the lock-up instant.
"""
from __future__ import annotations

import numpy as np


def plastic_impact(M, G, v, solve=None) -> tuple[np.ndarray, float]:
    """(v+, kinetic energy lost) of a perfectly plastic impact on constraints G v = 0:

        v+ = v - M^-1 G^T (G M^-1 G^T)^-1 G v,

    the impulse acts only through the constraints (G^T lambda), so the momentum u^T M v of every
    motion u the locked system allows (G u = 0) is kept and G v+ = 0; the energy lost is
    (v - v+)^T M (v - v+) / 2.  M: the mass matrix (dense, or sparse with ``solve``, a function
    X -> M^-1 X, e.g. a sparse LU's); G: the Jacobian of the constraints once locked, one row
    each (an engine whose latch stops one coordinate i passes the unit row e_i)."""
    G = np.atleast_2d(np.asarray(G, dtype=float))
    solve = (lambda X: np.linalg.solve(M, X)) if solve is None else solve
    MiGt = solve(np.ascontiguousarray(G.T))
    v_plus = v - MiGt @ np.linalg.solve(G @ MiGt, G @ v)
    dv = v - v_plus
    return v_plus, 0.5 * float(dv @ (M @ dv))
