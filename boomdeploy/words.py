"""Engine words (``f4``, ``exudyn:n_el=32``, ``mujoco:n=20``, a plug-in name,
``package.module:callable[:opt=val...]``), told apart without importing any engine: the CLI
refuses an unknown word before it loads numpy (compare/plugins.py resolves the known ones)."""
from __future__ import annotations

from importlib import metadata

from .case import ParameterError

GROUP = "boomdeploy.engines"
BUILTIN = ("exudyn", "mujoco")      # besides the reduced levels


def builtin_names() -> tuple[str, ...]:
    from .reduced.levels import NAMES

    return NAMES + BUILTIN


def is_import_word(spec: str) -> bool:
    """``module:callable[...]``: a second ':' field that is no ``name=value`` option."""
    head, *rest = spec.strip().split(":")
    return bool(rest) and "=" not in rest[0] and head not in builtin_names()


def entry_points() -> dict:
    """The installed plug-ins: name -> entry point of the group ``boomdeploy.engines``; a plug-in
    named like a built-in engine is left out with a warning (the built-in wins)."""
    import warnings

    eps = {ep.name: ep for ep in metadata.entry_points(group=GROUP)}
    for name in sorted(set(eps) & set(builtin_names())):
        warnings.warn(f"the plug-in {name!r} ({eps.pop(name).value}) is shadowed by the built-in engine of that "
                      "name: register it under another name", stacklevel=2)
    return eps


def check_word(spec: str) -> str:
    """``spec`` if it can name an engine (a built-in, an installed plug-in or an import word),
    else a ParameterError listing the known names."""
    name = spec.strip().split(":")[0]
    if is_import_word(spec) or name in builtin_names():
        return spec
    eps = entry_points()
    if name not in eps:
        raise ParameterError(f"unknown model {name!r}; known: {', '.join(builtin_names() + tuple(sorted(eps)))}; "
                             "or give package.module:callable (see docs/engines.md)")
    return spec
