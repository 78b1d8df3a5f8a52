"""A checked claim of the memo and the registry its checks join (one function per claim).

Each claim is a function over the run's Evidence (compare/reproduce/evidence.py), registered with
``@claim(id, text, memo's value, rule)``: it returns a ``Finding`` (our values, the verdict, the
cause it would give, the warnings), and the registry makes the ``Claim``.  A claim that does not
agree carries its cause (``Cause``): the memo is wrong, or the model cannot reach the claim, with
the evidence in numbers.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum
from typing import Callable

import numpy as np


class Verdict(str, Enum):
    AGREES = "agrees"
    PARTLY = "partly"
    DISAGREES = "disagrees"


class Fault(str, Enum):
    """Whose is a disagreement."""

    MEMO = "the memo is wrong"                   # its claim does not hold for its (derived) equations
    MODEL = "the model cannot reach it"          # our computation cannot test the claim as stated


@dataclass(frozen=True)
class Cause:
    """Why a claim does not agree: whose fault, the evidence (numbers), the erratum that explains
    it (E1..E7 of docs/errata.md) if one does."""

    fault: Fault
    evidence: str
    erratum: str = ""

    def __str__(self) -> str:
        return f"{self.fault.value}" + (f" (errata {self.erratum})" if self.erratum else "") + f": {self.evidence}"


@dataclass(frozen=True)
class Claim:
    """One claim of the memo checked: our values, the rule, the verdict and, unless it agrees, its
    cause (a claim cannot be "partly" or "disagrees" without one)."""

    id: str
    claim: str
    memo: str
    ours: str
    verdict: Verdict
    rule: str
    warnings: str = ""
    cause: Cause | None = None

    def __post_init__(self):
        if (self.verdict is Verdict.AGREES) != (self.cause is None):
            raise ValueError(f"claim {self.id}: verdict {self.verdict.value} "
                             + ("without a cause" if self.cause is None else "with a cause"))

    def row(self) -> dict:
        """The claims table's row."""
        return {"id": self.id, "claim": self.claim, "memo": self.memo, "ours": self.ours,
                "verdict": self.verdict.value, "fault": self.cause.fault.value if self.cause else "",
                "erratum": self.cause.erratum if self.cause else "",
                "cause": self.cause.evidence if self.cause else "", "rule": self.rule, "warnings": self.warnings}


@dataclass(frozen=True)
class Finding:
    """What a claim's check found: our values ({label: number or text}), the verdict, the cause it
    gives where it does not agree (asked only then: its numbers may not exist otherwise) and the
    warnings (the fragile first passages it read)."""

    ours: dict
    verdict: Verdict
    cause: Callable[[], Cause]
    warnings: str = ""


@dataclass(frozen=True)
class ClaimCheck:
    """A registered claim: its id, text, the memo's value and our rule, and the function that
    judges it on the evidence.  Calling it makes the Claim."""

    id: str
    claim: str
    memo: str
    rule: str
    judge: Callable = field(repr=False)

    def __call__(self, evidence) -> Claim:
        f = self.judge(evidence)
        ours = "; ".join(f"{k}: {fmt(v) if not isinstance(v, str) else v}" for k, v in f.ours.items())
        return Claim(self.id, self.claim, self.memo, ours, f.verdict, self.rule, f.warnings,
                     None if f.verdict is Verdict.AGREES else f.cause())


REGISTRY: dict[str, ClaimCheck] = {}
"""The claims by id, C1..C18 (compare/reproduce/claims.py imports the modules that register them)."""


def claim(id: str, text: str, memo: str, rule: str):
    """Register the decorated function (evidence -> Finding) as claim ``id``."""
    def register(judge) -> ClaimCheck:
        if id in REGISTRY:
            raise ValueError(f"claim {id} is registered twice")
        REGISTRY[id] = ClaimCheck(id, text, memo, rule, judge)
        return REGISTRY[id]
    return register


def agree(ok: bool | None, partly: bool = False) -> Verdict:
    return Verdict.AGREES if ok else (Verdict.PARTLY if partly else Verdict.DISAGREES)


def fmt(x) -> str:
    """A number of a claim's text: 4 digits, "-" where absent."""
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.4g}"


def worst(ks, values):
    """(k, value) where |value| is largest (nan-safe), for a cause's evidence."""
    i = int(np.nanargmax(np.abs(values)))
    return ks[i], values[i]


def combine(parts: list[tuple[Fault, str]], why: str = "") -> Cause:
    """One Cause of several parts, each of which alone fails the claim: the memo's fault if any part
    is, the evidence joined, then ``why`` (what explains the memo's parts) if there is one."""
    fault = Fault.MEMO if any(f is Fault.MEMO for f, _ in parts) else Fault.MODEL
    return Cause(fault, "; ".join(e for _, e in parts) + (f": {why}" if why and fault is Fault.MEMO else ""))
