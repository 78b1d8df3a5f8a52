"""Engine words and the registry of built-in engines, light on purpose: the CLI reads a word and
refuses a wrong one before numpy or any engine loads.

One grammar for every place that takes a word (``run --model``, ``--models``, ``certify``,
``get_engine``, ``check_engine``):

    f4 | ritz:modes=8 | exudyn:n_el=32:dtau=5e-4 | mujoco:n=20   a built-in engine and its options
    mycode[:opt=val...]                      a plug-in: a name in the entry-point group ``boomdeploy.engines``
    package.module:callable[:opt=val...]     a callable found on the Python path (compare/engines/plugins.py)

``parse_word`` reads a word once into an ``EngineWord`` (name, kind, options); ``option_value`` is
the one rule for an option's value (a whole number, a number, true/false, else the text).

A built-in engine is one ``BuiltIn`` entry in ``ENGINES`` (its name, its options with their types
and defaults, the factory that builds it, what it costs); each reduced level is one entry made
from reduced/levels.py.  compare/engines/registry.py builds the engine from the entry.  The
registry lives here, in the core, and names its factories by text because importing anything
under boomdeploy.compare loads numpy (the CLI's early refusal would pay for it).
"""
from __future__ import annotations

import enum
from dataclasses import dataclass, field
from importlib import metadata

from .case import ParameterError

GROUP = "boomdeploy.engines"
"""The entry-point group in which an installed package registers a plug-in engine by name."""

Value = int | float | bool | str


def option_value(text: str) -> Value:
    """An option's value from its text: an int, a float, true/false, or else the text itself (a
    plug-in's option may be a word, a solver's name; a built-in's options are typed by its entry)."""
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    if text in ("true", "false"):
        return text == "true"
    return text


def format_value(value: Value) -> str:
    """The text ``option_value`` reads back as ``value`` (repr keeps a float's every digit)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return repr(value) if isinstance(value, float) else str(value)


class Kind(enum.Enum):
    """How a word names its engine."""

    BUILTIN = "built-in"     # an entry of the registry
    PLUGIN = "plug-in"       # an entry point of GROUP
    IMPORT = "import"        # package.module:callable


@dataclass(frozen=True)
class EngineWord:
    """A parsed engine word: ``name`` is the engine's (``f4``, ``exudyn``, ``mycode``,
    ``package.module:callable``), ``options`` the ``name=value`` pairs in the order given;
    ``text``: the word as typed, for messages (not compared: ``parse_word(str(w)) == w``)."""

    name: str
    kind: Kind
    options: tuple[tuple[str, Value], ...] = ()
    text: str = field(default="", compare=False)

    @property
    def kwargs(self) -> dict[str, Value]:
        return dict(self.options)

    @property
    def target(self) -> tuple[str, str]:
        """(module, attribute path) of an import word."""
        module, attr = self.name.split(":")
        return module, attr

    def __str__(self) -> str:
        return self.name + "".join(f":{k}={format_value(v)}" for k, v in self.options)

    @property
    def said(self) -> str:
        """The word as typed, or its canonical text when it was made in code."""
        return self.text or str(self)


def parse_options(items: list[str], spec: str) -> dict[str, Value]:
    """The ``name=value`` fields after a word's name, each value read by ``option_value``; an
    empty field, a field without '=' and an option named twice are refused, naming the word."""
    options: dict[str, Value] = {}
    for item in items:
        if not item.strip():
            raise ParameterError(f"an empty engine option in {spec!r}")
        k, sep, v = item.partition("=")
        if not sep or not k.strip():
            raise ParameterError(f"engine option must be name=value, got {item!r} in {spec!r}")
        if k.strip() in options:
            raise ParameterError(f"engine option {k.strip()!r} given more than once in {spec!r}")
        options[k.strip()] = option_value(v.strip())
    return options


def parse_word(spec: str) -> EngineWord:
    """The one reading of an engine word.  A built-in name comes first; otherwise a second field
    without '=' makes ``module:callable``; anything else is a plug-in's name (looked up when the
    engine is made, ``check_word`` to refuse an unknown one early)."""
    text = spec.strip()
    head, *rest = (part.strip() for part in text.split(":"))
    if head in builtin_names():
        name, kind, items = head, Kind.BUILTIN, rest
    elif rest and "=" not in rest[0]:
        name, kind, items = f"{head}:{rest[0]}", Kind.IMPORT, rest[1:]
    else:
        name, kind, items = head, Kind.PLUGIN, rest
    return EngineWord(name, kind, tuple(parse_options(items, text).items()), text)


def is_import_word(spec: str) -> bool:
    """``module:callable[...]``: a second field that is no ``name=value`` option."""
    return parse_word(spec).kind is Kind.IMPORT


# ------------------------------------------------------------------ the registry of built-in engines
_NEEDS = {int: "a whole number", float: "a number", bool: "true or false"}
_ACCEPTS = {int: (int,), float: (int, float), bool: (bool,)}


def check_value(engine: str, key: str, value, kind: type, why: str) -> None:
    """An option meant to be an int, a float or a bool must be one (True is no number); other
    kinds take any value.  The message names the engine, the option and ``why`` it is typed."""
    if kind not in _ACCEPTS:
        return
    if not isinstance(value, _ACCEPTS[kind]) or (kind is not bool and isinstance(value, bool)):
        raise ParameterError(f"engine {engine!r}: option {key}={value!r} must be {_NEEDS[kind]} ({why})")


@dataclass(frozen=True)
class Option:
    """One option a built-in word takes: ``name=value`` of ``type`` (int, float, bool or str);
    ``default`` is the engine's own when the word leaves it out."""

    name: str
    type: type
    default: Value | None
    doc: str


@dataclass(frozen=True)
class BuiltIn:
    """A built-in engine: the word ``name``, the ``options`` its word takes, the ``factory``
    (``module:callable``, imported when the word is used) called with ``fixed``, the options given
    and ``post_lock_periods``; ``cost``: what one point costs and what the cost guard estimates it
    from (docs/engines.md's table); ``doc``: one line of what it is."""

    name: str
    factory: str
    options: tuple[Option, ...]
    doc: str
    cost: str
    fixed: tuple[tuple[str, Value], ...] = ()

    def check(self, word: EngineWord) -> dict[str, Value]:
        """The word's options as keyword arguments, each known to this engine and of its type."""
        known = {o.name: o for o in self.options}
        unknown = sorted(set(word.kwargs) - set(known))
        if unknown:
            takes = f"the option(s) {', '.join(known)}" if known else "no options"
            raise ParameterError(f"engine {word.said!r}: unknown option(s) {unknown}; {self.name} takes {takes}")
        for key, value in word.options:
            check_value(word.said, key, value, known[key].type, f"{self.name}'s {key} is {known[key].type.__name__}")
        return word.kwargs


_LEVEL_OPTIONS = {"modes": Option("modes", int, None, "N clamped-free modes (default by k, docs/ritz.md)")}

ENGINES: tuple[BuiltIn, ...] = (
    BuiltIn("exudyn", "boomdeploy.compare.engines.exudyn:ExudynEngine", (
        Option("n_el", int, None, "elements per boom (default: refined to the accuracy target)"),
        Option("dtau", float, None, "time step in tau (default: refined to the accuracy target)"),
        Option("full", bool, False, "both booms on one free hub (default: the symmetric half model)"),
        Option("estimate", bool, True, "error bars from a second discretisation"),
        Option("tau_max", float, None, "no lock-up by then is no-lockup (default: Case.tau_limit, at least 10)"),
        Option("tol_tau_D", float, 1e-3, "accuracy target of tau_D"),
        Option("tol_w_lock", float, 2e-3, "accuracy target of w_lock")),
        "the full flexible multibody model on Exudyn (ANCF cables, docs/models.md)",
        "seconds to minutes: element-steps at ~5 us (models/accuracy.py plan; its own guard inside deploy)"),
    BuiltIn("mujoco", "boomdeploy.compare.engines.mujoco:MujocoEngine", (
        Option("n", int, None, "elastic hinges of the chain (default by k, docs/mujoco.md)"),
        Option("dt", float, None, "RK4 step in tau (default: min(1e-4, 0.25 / omega_max))"),
        Option("tau_max", float, None, "no lock-up by then is no-lockup (default: Case.tau_limit, at least 10)"),
        Option("dtau_out", float, 2e-3, "spacing of the histories"),
        Option("wall_limit", float, 600.0, "wall-clock seconds before the run fails")),
        "the half model as a chain of rigid segments with elastic hinges on MuJoCo (docs/mujoco.md)",
        "seconds: RK4 steps times hinges at ~1 us (compare/engines/mujoco.py)"),
)
"""The built-in engines besides the reduced levels (which ``builtins`` adds, one per level)."""


def level_entry(level) -> BuiltIn:
    """The registry entry of a reduced level (a ``reduced.levels.Level``)."""
    cost = "milliseconds to a minute (by N)" if "modes" in level.options else "milliseconds"
    return BuiltIn(level.name, "boomdeploy.compare.engines.reduced:ReducedEngine",
                   tuple(_LEVEL_OPTIONS[o] for o in level.options), level.doc,
                   f"{cost}: the compiled solve's steps (reduced/cost.py)", (("level", level.name),))


def builtins() -> tuple[BuiltIn, ...]:
    """Every built-in engine: a registry entry per reduced level, then ``ENGINES``."""
    from .reduced.levels import REGISTRY

    return tuple(level_entry(lv) for lv in REGISTRY) + ENGINES


def builtin(name: str) -> BuiltIn:
    """The registry entry of a built-in engine, or a ParameterError naming the known ones."""
    for entry in builtins():
        if entry.name == name:
            return entry
    raise ParameterError(f"no built-in engine {name!r}; known: {', '.join(builtin_names())}")


def builtin_names() -> tuple[str, ...]:
    return tuple(entry.name for entry in builtins())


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
    """``spec`` if it can name an engine (a built-in with options it takes, an installed plug-in or
    an import word), else a ParameterError naming what is wrong (an unknown name: the known ones)."""
    word = parse_word(spec)
    if word.kind is Kind.BUILTIN:
        builtin(word.name).check(word)
    elif word.kind is Kind.PLUGIN:
        entry_point(word.name)
    return spec


def entry_point(name: str) -> metadata.EntryPoint:
    """The installed plug-in ``name``, or a ParameterError listing every engine name known."""
    eps = entry_points()
    if name not in eps:
        raise ParameterError(f"unknown model {name!r}; known: {', '.join(builtin_names() + tuple(sorted(eps)))}; "
                             "or give package.module:callable (see docs/engines.md)")
    return eps[name]
