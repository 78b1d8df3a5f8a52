"""``get_engine``: the engine of a word, built from its entry in the registry of built-in engines
(boomdeploy/words.py ``builtins``) or, for a plug-in word, found outside (plugins.py)."""
from __future__ import annotations

import importlib

from ...words import EngineWord, Kind, builtin, parse_word
from .base import Engine
from .plugins import plugin


def get_engine(spec: str | EngineWord, *, post_lock_periods: float | None = None) -> Engine:
    """An engine from a word or its parsed ``EngineWord``: a level ("f4", "rigid", "ritz[:modes=8]",
    ...), "exudyn[:n_el=32:dtau=5e-4]", "mujoco[:n=20:dt=1e-4]" (each with the options of its
    registry entry), an installed plug-in's name or "package.module:callable[:opt=val...]"."""
    word = parse_word(spec) if isinstance(spec, str) else spec
    if word.kind is not Kind.BUILTIN:
        return plugin(word, post_lock_periods=post_lock_periods)
    entry = builtin(word.name)
    options = entry.check(word)
    module, attr = entry.factory.split(":")
    factory = getattr(importlib.import_module(module), attr)       # only the engine the word names is loaded
    return factory(**dict(entry.fixed), post_lock_periods=post_lock_periods, **options)
