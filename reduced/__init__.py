"""The memo's reduced-order model: 3-DOF deployment equations (eq 3, levels linear, f1..f4, rigid),
closed-form limits (eqs 6-13) and the post-lock-up modal solution (eq 14); and, beyond the memo,
the ``ritz`` level (the geometrically exact boom in N modes).

``deploy(case, level)`` is the engine (reduced/run.py); ``levels`` describes every level (one
entry each); ``closed_form``, ``postlock``, ``derivation``, ``ritz`` are the parts.  The names
below are loaded on first use, so that importing ``boomdeploy.reduced.levels`` (the CLI's
parser) compiles nothing and loads no scipy.
"""
from __future__ import annotations

import importlib

from .levels import NAMES, PRINTED, REGISTRY, level

_LAZY = {"deploy": ".run", "lock_state": ".run", "check_level": ".run", "default_tolerances": ".run",
         "Tolerances": ".solve", "LockState": ".postlock", "DEFAULT_N_MODES": ".postlock"}

__all__ = ["deploy", "default_tolerances", "lock_state", "check_level", "NAMES", "PRINTED", "REGISTRY", "level",
           "Tolerances", "LockState", "DEFAULT_N_MODES"]


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name], __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))
