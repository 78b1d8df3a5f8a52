"""boomdeploy: deployment and lock-up of flexible space booms (NASA TM-87617, McGowan & Housner 1985).

The shared home of every layer: the case parameters, the result types and the CLI.
Engines live in boomdeploy.reduced (the memo's 3-DOF equations) and boomdeploy.models (Exudyn);
boomdeploy.compare puts them side by side.  The result types (boomdeploy/result.py, numpy) are
loaded on first use, so that the CLI answers ``--help`` and argument errors without numpy.
"""
from .case import Case, ParameterError, SIBoom

_RESULT = ("Caveat", "Concern", "Deployment", "Errors", "Failure", "Histories", "PostLock", "Status",
           "ScenarioResult", "LockUp", "Shape")

__all__ = ["Case", "SIBoom", "ParameterError", "Deployment", "Histories", "PostLock", "Status", "Failure",
           "Errors", "Caveat", "Concern", "ScenarioResult", "LockUp", "Shape"]


def __getattr__(name: str):
    if name in _RESULT:
        from . import result

        return getattr(result, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
