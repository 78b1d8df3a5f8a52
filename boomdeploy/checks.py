"""The number checks every record of the package runs on its inputs (the Case, the unit system,
the Scenario), each refusing a bad value with a ParameterError that names the parameter."""
from __future__ import annotations

import math


class ParameterError(ValueError):
    """A case or option that is out of its domain; the message names the parameter."""


def real(name: str, value, allow_inf: bool = False) -> float:
    """``value`` as a float, or a ParameterError naming ``name`` (no bools, no text, no nan)."""
    if isinstance(value, (bool, str, bytes)):   # "3" in a TOML file is text: a slip, not a number
        raise ParameterError(f"{name} must be a number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {value!r}") from None
    except OverflowError:   # an integer beyond a float (a TOML integer of 400 digits)
        raise ParameterError(f"{name} must be a number within a float's range, got an integer of "
                             f"{len(str(abs(value)))} digits") from None
    if math.isnan(x):
        raise ParameterError(f"{name} must be a finite number, got nan")
    if math.isinf(x) and not allow_inf:
        raise ParameterError(f"{name} must be finite, got {x}")
    return x


def positive(name: str, value, allow_inf: bool = False) -> float:
    x = real(name, value, allow_inf)
    if x <= 0:
        raise ParameterError(f"{name} must be > 0, got {x}")
    return x


def nonnegative(name: str, value) -> float:
    x = real(name, value)
    if x < 0:
        raise ParameterError(f"{name} must be >= 0, got {x}")
    return x
