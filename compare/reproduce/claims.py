"""The memo's claims checked against computations: every quantitative or qualitative claim of its
text (C1..C18), each one registered function over the run's Evidence (compare/reproduce/verdict.py),
with our values, a verdict, its cause where it does not agree, and a warning where it reads a
fragile first passage.  Every value is computed; the memo's values are its text's words.
"""
from __future__ import annotations

from . import claims_accuracy, claims_levels, claims_moment  # noqa: F401  (they register C1..C18)
from .evidence import Evidence
from .verdict import REGISTRY, Cause, Claim, ClaimCheck, Fault, Finding, Verdict, claim

__all__ = ["REGISTRY", "Cause", "Claim", "ClaimCheck", "Fault", "Finding", "Verdict", "check", "claim"]


def check(evidence: Evidence) -> list[Claim]:
    """Every registered claim judged on ``evidence``, in the order of their numbers."""
    return [REGISTRY[i](evidence) for i in sorted(REGISTRY, key=lambda i: int(i[1:]))]
