"""A package's names loaded on first use (PEP 562): importing the package loads only the modules
a caller's names come from (reduced/ without numba, models/ without Exudyn, compare/engines/
without MuJoCo)."""
from __future__ import annotations

import importlib
import sys


def lazy(package: str, names: dict[str, str]):
    """The module ``__getattr__`` and ``__dir__`` of ``package`` for ``names``: each name -> the
    relative module that defines it."""
    def __getattr__(name: str):
        if name in names:
            return getattr(importlib.import_module(names[name], package), name)
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__():
        return sorted(set(vars(sys.modules[package])) | set(names))

    return __getattr__, __dir__
