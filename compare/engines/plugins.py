"""Engines from outside the project: ``module:callable`` words, the ``boomdeploy.engines``
entry-point group, and ``Adapter``.

The callable a word names (boomdeploy/words.py has the grammar) is either a function
``fn(case, **options) -> Deployment`` (wrapped in an Adapter, the options passed as keyword
arguments and written into the cache key by themselves), or an engine object (name, key,
__call__); a frozen dataclass engine takes the options as field values.  ``post_lock_periods``
reaches every engine: a function must accept it as a keyword, an engine object as a field; one
that cannot gets a clear error before anything runs.  A built-in name wins over a plug-in's.
"""
from __future__ import annotations

import dataclasses
import importlib
import inspect
import json
import os
import sys
from dataclasses import dataclass, field
from typing import Callable

from ...case import Case, ParameterError
from ...result import Deployment
from ...words import EngineWord, Kind, check_value, entry_point, parse_word
from .base import engine_key, module_version


@dataclass(frozen=True)
class Adapter:
    """A third-party engine: ``fn(case, **options) -> Deployment`` under a name and a version.

    ``fn`` must be a module-level function (so that it pickles for process pools).  ``options``
    are passed to it as keyword arguments and are part of the cache key, so the two never
    disagree; ``post_lock_periods`` (when not None) is passed too, and fn must then accept it.
    ``Adapter.from_function(fn, **options)`` takes name and version from the function's module."""

    name: str
    fn: Callable[..., Deployment]
    version: str
    options: dict = field(default_factory=dict)
    post_lock_periods: float | None = None

    def __post_init__(self):
        check_adapter(self)

    @classmethod
    def from_function(cls, fn: Callable[..., Deployment], *, name: str | None = None,
                      version: str | None = None, post_lock_periods: float | None = None,
                      **options) -> "Adapter":
        return adapter(fn, name=name, version=version, post_lock_periods=post_lock_periods, **options)

    @property
    def key(self) -> str:
        return engine_key(self.name, {**self.options, "post_lock_periods": self.post_lock_periods}, self.version)

    def __call__(self, case: Case) -> Deployment:
        extra = {} if self.post_lock_periods is None else {"post_lock_periods": self.post_lock_periods}
        return self.fn(case, **self.options, **extra)


def plugin(word: EngineWord | str, *, post_lock_periods: float | None = None):
    """The engine of a plug-in word (an entry-point name or ``module:callable``, options after ':')."""
    if isinstance(word, str):
        word = parse_word(word)
    if word.kind is Kind.IMPORT:
        obj = _import(*word.target, word.said)
    else:
        ep = entry_point(word.name)
        try:
            obj = ep.load()
        except Exception as exc:
            raise ParameterError(f"the plug-in {word.name!r} ({ep.value}) does not load: "
                                 f"{type(exc).__name__}: {exc}") from None
    for reserved, why in (("name", "the engine's name is the word's"),
                          ("post_lock_periods", "it is set by --post-lock and, in certify, by the reference's window")):
        if reserved in word.kwargs:
            raise ParameterError(f"engine {word.said!r}: {reserved} is not an engine option ({why})")
    return as_engine(obj, name=word.name, post_lock_periods=post_lock_periods, **word.kwargs)


def _import(module_name: str, attr: str, spec: str):
    if os.getcwd() not in sys.path and "" not in sys.path:
        sys.path.insert(0, os.getcwd())      # as `python -m` does: the working folder's modules first
    try:
        obj = importlib.import_module(module_name)
    except Exception as exc:
        raise ParameterError(f"engine {spec!r}: cannot import module {module_name!r}: "
                             f"{type(exc).__name__}: {exc}") from None
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise ParameterError(f"engine {spec!r}: module {module_name!r} has no {attr!r}")
        obj = getattr(obj, part)
    return obj


def is_engine(obj) -> bool:
    return callable(obj) and not inspect.isfunction(obj) and not inspect.isclass(obj) \
        and hasattr(obj, "name") and hasattr(obj, "key")


def as_engine(obj, *, name: str | None = None, post_lock_periods: float | None = None, **options):
    """An engine from a function (wrapped in an Adapter) or an engine object (options as fields)."""
    if is_engine(obj):
        changes = dict(options)
        if post_lock_periods is not None:
            changes["post_lock_periods"] = post_lock_periods
        if not changes:
            return obj
        if not dataclasses.is_dataclass(obj):
            raise ParameterError(f"engine {obj.name!r} is not a dataclass: it takes no options "
                                 f"({', '.join(sorted(changes))})")
        fields = {f.name: f for f in dataclasses.fields(obj)}
        unknown = sorted(set(changes) - set(fields))
        if unknown:
            raise ParameterError(f"engine {obj.name!r} has no option(s) {unknown}; its fields: {sorted(fields)}")
        for key, value in options.items():   # as a function's parameters: by annotation or present value
            _check_type(obj.name, key, value, inspect.Parameter(key, inspect.Parameter.KEYWORD_ONLY,
                                                                default=getattr(obj, key), annotation=fields[key].type))
        return dataclasses.replace(obj, **changes)
    if inspect.isclass(obj):
        raise ParameterError(f"engine {name!r} is the class {obj.__name__}: name an instance of it (an engine "
                             "object with name, key and __call__) or a function of a Case")
    if not callable(obj):
        raise ParameterError(f"engine {name!r} is {type(obj).__name__}, neither a function of a Case nor an "
                             "engine object")
    return adapter(obj, name=name, post_lock_periods=post_lock_periods, **options)


def adapter(fn, *, name: str | None = None, version: str | None = None,
            post_lock_periods: float | None = None, **options) -> Adapter:
    """``Adapter.from_function``: name defaults to ``module:function``, version to the module's
    (``module_version``: its ``__version__`` or its distribution's, with a hash of its source)."""
    module = sys.modules.get(getattr(fn, "__module__", None) or "")
    if name is None:
        name = f"{getattr(fn, '__module__', '?')}:{getattr(fn, '__qualname__', type(fn).__name__)}"
    if version is None:
        version = module_version(module)
    return Adapter(name=name, fn=fn, version=version, options=options, post_lock_periods=post_lock_periods)


def check_adapter(a: Adapter) -> None:
    """An Adapter's parts, checked when it is made (the message names what is wrong)."""
    if not isinstance(a.name, str) or not a.name.strip():
        raise ParameterError(f"engine name must be non-empty text, got {a.name!r}")
    if not callable(a.fn):
        raise ParameterError(f"engine {a.name!r}: fn must be callable, got {a.fn!r}")
    if not isinstance(a.version, str):
        raise ParameterError(f"engine {a.name!r}: version must be text, got {a.version!r}")
    try:
        json.dumps(a.options, sort_keys=True)
    except TypeError:
        raise ParameterError(f"engine {a.name!r}: options must be numbers, text or booleans (they go "
                             f"into the cache key), got {a.options!r}") from None
    if a.post_lock_periods is not None:
        from ...result import check_periods

        check_periods("post_lock_periods", a.post_lock_periods)
    extra = {} if a.post_lock_periods is None else {"post_lock_periods": a.post_lock_periods}
    try:
        sig = inspect.signature(a.fn)
    except (TypeError, ValueError):
        return                          # a builtin without a signature: found out when it runs
    try:
        sig.bind(None, **a.options, **extra)
    except TypeError as exc:
        what = "post_lock_periods" if extra and "post_lock_periods" in str(exc) else "option"
        raise ParameterError(f"engine {a.name!r} does not take this {what}: {exc} (its signature: "
                             f"{getattr(a.fn, '__name__', a.fn)}{sig})") from None
    for key, value in a.options.items():
        if key in sig.parameters:
            _check_type(a.name, key, value, sig.parameters[key])


_KINDS = {"float": float, "int": int, "bool": bool}


def _check_type(engine: str, key: str, value, param: inspect.Parameter) -> None:
    """An option whose parameter is annotated float, int or bool, or has such a default, must be
    one (a word's text that is not a number reaches the function as text)."""
    ann = param.annotation
    annotated = ann if isinstance(ann, str) else getattr(ann, "__name__", None)
    kind, why = annotated, f"annotated {annotated}"
    if kind not in _KINDS and param.default is not inspect.Parameter.empty and param.default is not None:
        kind, why = type(param.default).__name__, f"its default is {param.default!r}"
    if kind in _KINDS:
        check_value(engine, key, value, _KINDS[kind], why)
