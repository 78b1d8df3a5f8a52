"""Moved to compare/reproduce/ (issue 23): the claims' types and registry are in verdict.py, the
claims in claims_*.py, the errata's consequences in errata.py, the one-mode comparison in one_mode.py."""
from .reproduce.verdict import Cause, Claim, Fault, Verdict  # noqa: F401  deprecated alias, issue 23
from .reproduce.errata import errata_consequences  # noqa: F401  deprecated alias, issue 23
from .reproduce.one_mode import one_mode_vs_full  # noqa: F401  deprecated alias, issue 23
