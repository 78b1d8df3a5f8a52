"""The command line's inputs checked before any work: case parameters, lists, grids, engines,
output paths.  Each refusal is a ParameterError naming the option."""
from __future__ import annotations

import argparse
import math

from ..case import ParameterError
from ..cost import check_count
from .parser import FLAGS, number


def case_given(args) -> dict:
    """The case parameters given on the command line (the others take Case's defaults)."""
    return {name: getattr(args, name) for name in FLAGS if getattr(args, name) is not None}


def check_post_lock(periods):
    if periods is not None:
        from ..result import check_periods

        check_periods("--post-lock", periods)


def check_out(path: str) -> None:
    """Refuse a table name, or a place it cannot be written, before the computation, not after it."""
    from ..compare.files import check_file

    if not path.endswith((".csv", ".md")):
        raise ParameterError(f"--out must end in .csv or .md, got {path!r}")
    check_file("--out", path)


def grid_number(flag: str, text: str) -> float:
    try:
        x = number(text)
    except argparse.ArgumentTypeError as exc:
        raise ParameterError(f"{flag}: {exc}") from None
    if math.isnan(x):
        raise ParameterError(f"{flag}: not a number: {text!r}")
    return x


def repeats(items) -> list:
    """The items given more than once, sorted (counted once each: a grid may hold 1e6 values)."""
    from collections import Counter

    return sorted(x for x, n in Counter(items).items() if n > 1)


def items(text: str, flag: str) -> list[str]:
    """The items of a comma-separated list (--models, --cases, --values, --shapes-at): an empty or
    a repeated item is refused by ``flag`` (a slip, which the list would silently drop or run twice)."""
    items = [w.strip() for w in text.split(",")]
    if "" in items:
        raise ParameterError(f"{flag}: an empty item in {text!r}")
    repeated = repeats(items)
    if repeated:
        raise ParameterError(f"{flag}: {', '.join(map(repr, repeated))} given more than once in {text!r}")
    return items


def read_engines(text: str, post_lock, allow_expensive: bool = False):
    from ..compare import get_engine

    words = items(text, "--models")
    engines = [get_engine(w, post_lock_periods=post_lock) for w in words]
    seen = {}
    for w, e in zip(words, engines):        # ritz:modes=2 and ritz:modes=02: one engine twice
        if e.key in seen:
            raise ParameterError(f"--models: {seen[e.key]!r} and {w!r} are the same engine")
        seen[e.key] = w
    return [allowing(e, allow_expensive) for e in engines]


def allowing(engine, allow_expensive: bool):
    """``engine``, told of --allow-expensive where it keeps a guard of its own."""
    from ..compare.engines import allowing_expensive

    return allowing_expensive(engine) if allow_expensive else engine


def grid(args) -> list[float]:
    if args.values is not None:
        flag = "--values"
        vals = [grid_number("--values", v) for v in items(args.values, "--values")]
    else:
        flag = "--logspace" if args.logspace else "--linspace"
        import numpy as np

        a, b, n = args.logspace or args.linspace
        a, b = grid_number(flag, a), grid_number(flag, b)
        if not (math.isfinite(a) and math.isfinite(b)):
            raise ParameterError(f"{flag} needs finite START and STOP, got {a} and {b}")
        if not n.isdigit():
            raise ParameterError(f"the number of values must be a whole number, got {n!r}")
        n = int(n)
        if n < 1:
            raise ParameterError(f"the number of values must be >= 1, got {n}")
        check_count(flag, n, args.allow_expensive)     # before a grid of 1e8 values is made
        if args.logspace and (a <= 0 or b <= 0):
            raise ParameterError("--logspace needs START and STOP > 0")
        vals = [float(v) for v in (np.geomspace(a, b, n) if args.logspace else np.linspace(a, b, n))]
    repeated = repeats(vals)
    if repeated:                  # 1 and 1.0, or --linspace 1 1 3: the same point more than once
        raise ParameterError(f"{flag}: {', '.join(f'{v:g}' for v in repeated)} given more than once")
    return vals
