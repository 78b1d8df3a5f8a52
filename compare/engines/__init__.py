"""Engines: anything that maps a Case to a Deployment, and the one way to get one from its word.

- base.py: the ``Engine`` interface compare/ knows, the cache key, versions, ``safe_run`` (every
  result through the schema check) and ``check_points`` (the cost guard);
- registry.py: ``get_engine``, which builds a built-in engine from its entry in the registry
  (boomdeploy/words.py: name, options with types and defaults, factory, cost) or finds a plug-in;
- one module per built-in kind: reduced.py (the reduced levels, ritz among them), exudyn.py (the
  full model), mujoco.py (MuJoCo's shell) over mujoco_chain.py (its physics);
- plugins.py: ``Adapter`` and the engines from outside (``module:callable``, entry points).

Adding a built-in engine is a module here and one ``BuiltIn`` entry (docs/engines.md).  The names
below are loaded on first use, so that a word's engine loads only its own library.
"""
from __future__ import annotations

from ...lazy import lazy

from ...words import BuiltIn, EngineWord, Kind, Option, builtins, format_value, option_value, parse_word

_LAZY = {
    **dict.fromkeys(("Engine", "engine_key", "build_version", "module_version", "engine_version", "describe",
                     "safe_run", "point_costs", "check_points", "allowing_expensive"), ".base"),
    "get_engine": ".registry",
    "ReducedEngine": ".reduced",
    "ExudynEngine": ".exudyn",
    "MujocoEngine": ".mujoco",
    **dict.fromkeys(("Adapter", "adapter", "as_engine", "is_engine", "check_adapter", "plugin"), ".plugins"),
}

__all__ = [*_LAZY, "BuiltIn", "EngineWord", "Kind", "Option", "builtins", "format_value", "option_value",
           "parse_word"]


__getattr__, __dir__ = lazy(__name__, _LAZY)
