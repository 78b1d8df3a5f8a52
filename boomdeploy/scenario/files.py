"""A scenario's TOML files: ``read``/``loads`` (every error names the file and the key),
``dumps``/``write`` (read back to an equal scenario), and the dictionaries between them."""
from __future__ import annotations

import math
import os
import stat
import tomllib
from dataclasses import MISSING, fields

from ..checks import ParameterError
from ..units import Scales
from .boom import Boom
from .laws import Expression
from .parts import DRIVES, HUBS, LATCHES
from .records import End, Scenario, Solver

def _table(cls, d, where, kinds=None):
    """A dataclass from a TOML table: unknown keys are refused by name, missing ones named."""
    if not isinstance(d, dict):
        raise ParameterError(f"{where} must be a table ([{where}] or {{ kind = ... }}), got {d!r}")
    d = dict(d)
    if kinds is not None:
        kind = d.pop("kind", None)
        if kind not in kinds:
            raise ParameterError(f"{where}.kind must be one of {sorted(kinds)}, got {kind!r}")
        cls = kinds[kind]
    names = {f.name for f in fields(cls)}
    unknown = set(d) - names
    if unknown:
        raise ParameterError(f"{where}: unknown key(s) {sorted(unknown)} (known: {sorted(names)})")
    missing = [f.name for f in fields(cls) if f.name not in d and f.default is MISSING and f.default_factory is MISSING]
    if missing:
        raise ParameterError(f"{where}{'' if kinds is None else f' ({cls.kind})'} needs {', '.join(missing)}")
    return cls(**d)


def from_dict(d: dict) -> Scenario:
    """A Scenario from the dictionary of a TOML file (``[hub]``, ``[[boom]]``, ``[end]``, ``[scales]``,
    ``[solver]``)."""
    unknown = set(d) - {"name", "hub", "boom", "end", "scales", "solver"}
    if unknown:
        raise ParameterError(f"unknown top-level key(s) {sorted(unknown)} (known: name, hub, boom, end, scales, solver)")
    for key in ("hub", "boom", "end"):
        if key not in d:
            raise ParameterError(f"the scenario needs [{key}]" if key != "boom" else "the scenario needs [[boom]] tables")
    booms = []
    for i, b in enumerate(d["boom"] if isinstance(d["boom"], list) else [d["boom"]]):
        if not isinstance(b, dict):
            raise ParameterError(f"boom[{i}] must be a [[boom]] table, got {b!r}")
        b = dict(b)
        if isinstance(b.get("drive"), list):   # drives in parallel: [[boom.drive]] tables
            b["drive"] = tuple(_table(None, x, f"boom[{i}].drive[{j}]", DRIVES) for j, x in enumerate(b["drive"]))
        elif "drive" in b:
            b["drive"] = _table(None, b["drive"], f"boom[{i}].drive", DRIVES)
        if "latch" in b:
            b["latch"] = _table(None, b["latch"], f"boom[{i}].latch", LATCHES)
        booms.append(_table(Boom, b, f"boom[{i}]"))
    return Scenario(hub=_table(None, d["hub"], "hub", HUBS), booms=tuple(booms), end=_table(End, d["end"], "end"),
                    scales=_table(Scales, d.get("scales", {}), "scales"),
                    solver=_table(Solver, d.get("solver", {}), "solver"), name=d.get("name", ""))


def loads(text: str, source: str | None = None) -> Scenario:
    """The scenario of TOML ``text``; ``source``: where it came from, named in every error."""
    where = f"{source}: " if source else ""
    try:
        return from_dict(tomllib.loads(text))
    except tomllib.TOMLDecodeError as err:
        raise ParameterError(f"{where}not a TOML file: {err}") from None
    except RecursionError:   # tomllib parses arrays and inline tables recursively
        raise ParameterError(f"{where}not a scenario file: its arrays or inline tables are nested too deeply "
                             f"for the TOML reader") from None
    except ParameterError as err:
        raise ParameterError(f"{where}{err}") from None


SCENARIO_FILE_LIMIT = 2**24
"""bytes: the largest scenario file read (16 MiB; the examples are ~1 kB): /dev/zero or a wrong
file is refused instead of read until memory runs out."""


def read(path) -> Scenario:
    """The scenario of TOML file ``path``; a ParameterError naming it for anything that is not one."""
    try:    # O_NONBLOCK: a FIFO opens at once (and is refused by fstat), instead of waiting for a writer
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    except OSError as err:
        raise ParameterError(f"cannot read scenario file {path}: {err.strerror}") from None
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise ParameterError(f"{path}: not a scenario file: not a regular file (a FIFO, a device or a folder)")
    with open(fd, "rb") as f:
        try:
            data = f.read(SCENARIO_FILE_LIMIT + 1)
        except OSError as err:
            raise ParameterError(f"cannot read scenario file {path}: {err.strerror}") from None
    if len(data) > SCENARIO_FILE_LIMIT:
        raise ParameterError(f"{path}: not a scenario file: longer than {SCENARIO_FILE_LIMIT >> 20} MiB")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:   # TOML is UTF-8 (a file saved as UTF-16, say)
        raise ParameterError(f"{path}: not a TOML file: not UTF-8 text ({err.reason} at byte {err.start})") from None
    return loads(text, source=str(path))


def to_dict(s: Scenario, name_functions: bool = False) -> dict:
    """The TOML dictionary of a scenario (expressions as their strings; a Python function has no
    TOML form: ParameterError, or with ``name_functions`` a record ``{"python_function": name}``
    that says what ran but cannot be read back)."""
    def table(obj, where):
        out = {"kind": obj.kind} if hasattr(type(obj), "kind") else {}
        for f in fields(obj):
            value = getattr(obj, f.name)
            if isinstance(value, Expression):
                if isinstance(value.source, str):
                    value = value.source
                elif name_functions:
                    value = {"python_function": getattr(value.source, "__qualname__", repr(value.source))}
                else:
                    raise ParameterError(f"{where}.{f.name} is a Python function: it has no TOML form "
                                         "(write it as an expression string)")
            elif hasattr(value, "check"):
                value = table(value, f"{where}.{f.name}")
            elif isinstance(value, tuple) and value and hasattr(value[0], "check"):
                value = [table(x, f"{where}.{f.name}[{j}]") for j, x in enumerate(value)]
            elif isinstance(value, tuple):
                value = list(value)
            if value is not None:
                out[f.name] = value
        return out

    return {"name": s.name, "hub": table(s.hub, "hub"), "end": table(s.end, "end"),
            "scales": table(s.scales, "scales"), "solver": table(s.solver, "solver"),
            "boom": [table(b, f"boom[{i}]") for i, b in enumerate(s.booms)]}


_TOML_ESCAPES = {"\\": "\\\\", '"': '\\"', "\n": "\\n", "\t": "\\t", "\r": "\\r"}


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)   # repr: round-trips exactly
    if isinstance(v, str):   # a TOML basic string: backslash, quote and every control character escaped
        return '"' + "".join(_TOML_ESCAPES.get(c) or (f"\\u{ord(c):04x}" if ord(c) < 0x20 or ord(c) == 0x7f else c)
                             for c in v) + '"'
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    raise ParameterError(f"no TOML form for {v!r}")


def dumps(s: Scenario) -> str:
    """TOML text of a scenario (tomllib reads it back to an equal scenario)."""
    d = to_dict(s)
    lines = [f"name = {_value(d['name'])}", ""]

    def emit(header, table):
        lines.append(header)
        subtables = []
        for k, v in table.items():
            if isinstance(v, dict) or (isinstance(v, list) and v and isinstance(v[0], dict)):
                subtables.append((k, v))
            else:
                lines.append(f"{k} = {_value(v)}")
        lines.append("")
        return subtables

    for key in ("hub", "end", "scales", "solver"):
        emit(f"[{key}]", d[key])
    for b in d["boom"]:
        for k, v in emit("[[boom]]", b):
            for x in v if isinstance(v, list) else [v]:
                emit(f"[[boom.{k}]]" if isinstance(v, list) else f"[boom.{k}]", x)
    return "\n".join(lines)


def write(s: Scenario, path) -> None:
    text = dumps(s)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
