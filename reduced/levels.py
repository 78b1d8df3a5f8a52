"""The names of the reduced levels, light to import (no numba, scipy or sympy): what the CLI's
parser offers.

LEVELS: the memo's levels, linear (f = 0), f1..f4 (eqs 4a-4d, A7-A10), rigid (eq 7); PRINTED: its
equations as printed where they differ from the derivation (docs/errata.md).  The same tuples as
reduced/_generated.py writes (tests/test_cli.py checks that they agree).
"""

LEVELS = ("linear", "f1", "f2", "f3", "f4", "rigid")
PRINTED = ("f4-printed", "rigid-printed")
