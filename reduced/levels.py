"""The registry of reduced levels: each level described once, here.

Figures (colour, label, line style), engines and the CLI (names, options), the derivation (which
levels it generates) and the tests (which conservation laws to check) all read this table, so a
level is added by adding one entry (and its equations).  Light on purpose: importing it imports
neither numba, scipy nor sympy (the CLI builds its parser from it).

Fields of a ``Level``:

- ``name``       the word users type (CLI ``--model``, engine specs, result ``model``)
- ``label``      legend label (matplotlib mathtext); ``color``, ``dashed``: line style in figures
- ``equations``  how its equations are built: ``"derived"`` (sympy, reduced/derivation.py ->
                 reduced/_generated.py, solved by reduced/solve.py) or ``"ritz"`` (assembled
                 numerically from N assumed modes, reduced/ritz_equations.py, solved by
                 reduced/ritz.py)
- ``energy``     the hubs ("fixed", "free") on which it conserves energy without the damper
- ``momentum``   whether it conserves y-momentum with a free hub
- ``memo``       one of the memo's approximation levels of figs 5b, 6b (linear, f1..f4)
- ``printed``    the memo's equations as printed where they differ from the derivation (errata)
- ``options``    engine options it takes (``ritz:modes=8``)
- ``flexible``   whether the boom bends (False: w = 0, no flexural mode sets the step)
- ``inextensible`` whether the boom keeps its length: the axial tip displacement u = -(3/5) w^2
                 (eq 2) enters its post-lock-up start (eq 14); the others keep u = 0
- ``doc``        one line: what it is, with the memo's equation numbers
"""
from __future__ import annotations

from dataclasses import dataclass

from ..case import ParameterError

BOTH = ("fixed", "free")


@dataclass(frozen=True)
class Level:
    name: str
    label: str
    color: str
    doc: str
    equations: str = "derived"
    energy: tuple = ()
    momentum: bool = False
    memo: bool = False
    printed: bool = False
    dashed: bool = False
    options: tuple = ()
    flexible: bool = True
    inextensible: bool = False


REGISTRY = (
    Level("linear", "linear", "tab:blue", "eq (3) with f = 0 (M keeps its sin theta terms)",
          energy=("fixed",), memo=True),
    Level("f1", "$f_1$", "tab:purple", "nonlinear kinematic terms, first order in w (eq 4b, A7)",
          momentum=True, memo=True),
    Level("f2", "$f_2$", "tab:olive", "f1 + the quadratic kinematic terms (eq 4c, A8)",
          energy=BOTH, momentum=True, memo=True),
    Level("f3", "$f_3$", "tab:green", "f2 + differential stiffness (eq 4d, A9)", momentum=True, memo=True),
    Level("f4", "$f_4$", "tab:red", "f3 + the first-order structural terms, inextensible (A10)",
          energy=BOTH, momentum=True, memo=True, inextensible=True),
    Level("rigid", "rigid boom", "tab:gray", "w = 0, eq (7) derived", energy=BOTH, momentum=True,
          dashed=True, flexible=False),
    Level("ritz", "ritz, N modes", "tab:cyan", "geometrically exact inextensible boom, N clamped-free "
          "modes of its angle field (beyond the memo)", equations="ritz", energy=BOTH, momentum=True,
          options=("modes",)),
    Level("f4-printed", "$f_4$, (A10) as printed", "tab:orange", "f4 with (A10) as printed (errata E3; "
          "its v row is f4's)", momentum=True, printed=True, dashed=True, inextensible=True),
    Level("rigid-printed", "eq (7) as printed", "tab:gray", "eq (7) as printed (errata E4)", printed=True,
          dashed=True, flexible=False),
)

BY_NAME = {lv.name: lv for lv in REGISTRY}
NAMES = tuple(BY_NAME)
DERIVED = tuple(lv.name for lv in REGISTRY if lv.equations == "derived" and not lv.printed)
PRINTED = tuple(lv.name for lv in REGISTRY if lv.printed)
MEMO = tuple(lv.name for lv in REGISTRY if lv.memo)


def level(name: str) -> Level:
    """The entry of a level, or a ParameterError listing the known ones."""
    try:
        return BY_NAME[name]
    except KeyError:
        raise ParameterError(f"model must be one of {', '.join(NAMES)}; got {name!r}") from None


MAX_MODES = 32
"""The most modes the ritz level takes: measured by a new user at k = 1, zeta = 0, one solve took
41.8 s at N = 32 and over 200 s at N = 48 and 64, inside compiled code that does not return to
Python (a KeyboardInterrupt waits for its end; `boomdeploy run` lets Ctrl-C end the process)."""


def check_modes(name: str, modes) -> int | None:
    """The ritz level's N: None (its default) or an integer >= 1, on that level only."""
    if modes is None:
        return None
    if "modes" not in level(name).options:
        raise ParameterError(f"modes applies to the ritz level only, not to {name!r}")
    if isinstance(modes, bool) or not isinstance(modes, int) or modes < 1:
        raise ParameterError(f"modes must be an integer >= 1, got {modes!r}")
    if modes > MAX_MODES:
        raise ParameterError(f"modes must be at most {MAX_MODES}, got {modes}: the compiled solve's step follows "
                             "the top mode (~N^2 / sqrt(k)), so N = 32 takes ~40 s at k = 1 and N = 48 over 200 s, "
                             "inside compiled code; the level converges by N = 16 (docs/ritz.md)")
    return modes
