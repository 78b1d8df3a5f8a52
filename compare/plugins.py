"""Engines from outside the project: ``module:callable`` words, the ``boomdeploy.engines``
entry-point group, and ``Adapter.from_function``.

A CLI word (``--models``, ``run --model``, ``certify``) names an engine one of three ways:

    f4 | exudyn:n_el=32 | mujoco:n=20        a built-in engine (compare/engines.py get_engine)
    mycode                                    a name an installed package registers in the entry-point
                                              group ``boomdeploy.engines`` (built-in names win)
    package.module:callable[:opt=val...]      found on the Python path as imports are (the working
                                              folder first, as ``python -m`` does)

The callable is either a function ``fn(case, **options) -> Deployment`` (wrapped in an Adapter,
the options passed as keyword arguments and written into the cache key by themselves), or an
engine object (name, key, __call__); a frozen dataclass engine takes the options as field
values.  ``post_lock_periods`` reaches every engine: a function must accept it as a keyword, an
engine object as a field; one that cannot gets a clear error before anything runs.
"""
from __future__ import annotations

import dataclasses
import functools
import hashlib
import importlib
import inspect
import json
import os
import sys
from importlib import metadata

from ..case import ParameterError

from ..words import GROUP, check_word, entry_points, is_import_word  # noqa: F401  (GROUP: the group's name)


def _value(text: str):
    from .engines import option_value

    try:
        return option_value(text)
    except ParameterError:
        return text           # plug-in options may be words (a solver's name)


def parse_options(items: list[str], spec: str, value=_value) -> dict:
    """The ``name=value`` options after an engine word's first field, each value read by ``value``;
    an option named twice is refused (the later one silently won)."""
    options = {}
    for item in items:
        if not item.strip():                # exudyn: or exudyn:n_el=4: (was silently dropped)
            raise ParameterError(f"an empty engine option in {spec!r}")
        k, sep, v = item.partition("=")
        if not sep or not k.strip():
            raise ParameterError(f"engine option must be name=value, got {item!r} in {spec!r}")
        if k.strip() in options:
            raise ParameterError(f"engine option {k.strip()!r} given more than once in {spec!r}")
        options[k.strip()] = value(v.strip())
    return options


def plugin(spec: str, *, post_lock_periods: float | None = None):
    """The engine of a plug-in word (an entry-point name or ``module:callable``, options after ':')."""
    text = spec.strip()
    if is_import_word(text):
        module_name, attr, *items = text.split(":")
        obj = _import(module_name.strip(), attr.strip(), text)
        name = f"{module_name.strip()}:{attr.strip()}"
    else:
        name, *items = check_word(text).split(":")
        eps = entry_points()
        try:
            obj = eps[name].load()
        except Exception as exc:
            raise ParameterError(f"the plug-in {name!r} ({eps[name].value}) does not load: "
                                 f"{type(exc).__name__}: {exc}") from None
    options = parse_options(items, text)
    for reserved, why in (("name", "the engine's name is the word's"),
                          ("post_lock_periods", "it is set by --post-lock and, in certify, by the reference's window")):
        if reserved in options:
            raise ParameterError(f"engine {text!r}: {reserved} is not an engine option ({why})")
    return as_engine(obj, name=name, post_lock_periods=post_lock_periods, **options)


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
            post_lock_periods: float | None = None, **options):
    """``Adapter.from_function``: name defaults to ``module:function``, version to the module's
    ``__version__`` or its distribution's version, with a hash of the module's source appended
    (so editing the file reruns a cached sweep)."""
    from .engines import Adapter

    module = sys.modules.get(getattr(fn, "__module__", None) or "")
    if name is None:
        name = f"{getattr(fn, '__module__', '?')}:{getattr(fn, '__qualname__', type(fn).__name__)}"
    if version is None:
        version = _module_version(module)
    return Adapter(name=name, fn=fn, version=version, options=options, post_lock_periods=post_lock_periods)


def _module_version(module) -> str:
    if module is None:
        return "unversioned"
    version = getattr(module, "__version__", None)
    if version is None:
        top = module.__name__.split(".")[0]
        dists = metadata.packages_distributions().get(top, [])
        version = metadata.version(dists[0]) if dists else "unversioned"
    try:
        source = inspect.getsource(module).encode()
    except (OSError, TypeError):
        return str(version)
    return f"{version}+src{hashlib.sha256(source).hexdigest()[:10]}"


def check_adapter(a) -> None:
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
        from ..result import check_periods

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


_NUMBERS = {"float": (int, float), "int": (int,), "bool": (bool,)}


def _check_type(engine: str, key: str, value, param: inspect.Parameter) -> None:
    """An option whose parameter is annotated float, int or bool, or has such a default, must be
    one (a CLI word's text that is not a number reaches the function as text)."""
    ann = param.annotation
    annotated = ann if isinstance(ann, str) else getattr(ann, "__name__", None)
    kind, why = annotated, f"annotated {annotated}"
    if kind not in _NUMBERS and param.default is not inspect.Parameter.empty and param.default is not None:
        kind, why = type(param.default).__name__, f"its default is {param.default!r}"
    if kind not in _NUMBERS:
        return
    if not isinstance(value, _NUMBERS[kind]) or (kind != "bool" and isinstance(value, bool)):
        need = {"float": "a number", "int": "a whole number", "bool": "true or false"}[kind]
        raise ParameterError(f"engine {engine!r}: option {key}={value!r} must be {need} ({why})")


def engine_version(engine) -> str | None:
    """The version an engine states; for an engine object that states none, its module's (the
    ``__version__`` or distribution version with a hash of the module's source, as an Adapter's),
    so that editing the engine's file reruns a cached sweep (a new user's edit was served from the
    cache); None where neither is known."""
    v = getattr(engine, "version", None)
    if v is not None:
        return str(v)
    module = sys.modules.get(type(engine).__module__)
    return None if module is None else _module_version_cached(module.__name__)


@functools.lru_cache(maxsize=None)
def _module_version_cached(name: str) -> str:
    return _module_version(sys.modules[name])


def describe(engine) -> dict:
    """Name, version and cache key of an engine: what tables and reports record."""
    return {"name": engine.name, "version": engine_version(engine), "key": engine.key}
