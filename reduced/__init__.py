"""The memo's reduced-order model: 3-DOF deployment equations (eq 3, levels linear, f1..f4, rigid),
closed-form limits (eqs 6-13) and the post-lock-up modal solution (eq 14); and, beyond the memo,
the ``ritz`` level (the geometrically exact boom in N modes).

``deploy(case, level)`` is the engine (reduced/run.py); ``levels`` describes every level (one
entry each); ``closed_form``, ``postlock``, ``derivation``, ``ritz`` are the parts.  The names
below are loaded on first use, so that importing ``boomdeploy.reduced.levels`` (the CLI's
parser) compiles nothing and loads no scipy.
"""
from __future__ import annotations

from ..lazy import lazy

from .levels import NAMES, PRINTED, REGISTRY, level

_LAZY = {"deploy": ".run", "lock_state": ".run", "check_level": ".run", "default_tolerances": ".run",
         "Tolerances": ".solve", "LockState": ".postlock", "DEFAULT_N_MODES": ".postlock"}

__all__ = ["deploy", "default_tolerances", "lock_state", "check_level", "NAMES", "PRINTED", "REGISTRY", "level",
           "Tolerances", "LockState", "DEFAULT_N_MODES"]


__getattr__, __dir__ = lazy(__name__, _LAZY)
