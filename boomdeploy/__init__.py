"""boomdeploy: deployment and lock-up of flexible space booms (NASA TM-87617, McGowan & Housner 1985).

The shared home of every layer: the case parameters, the result types and the CLI.
Engines live in boomdeploy.reduced (the memo's 3-DOF equations) and boomdeploy.models (Exudyn);
boomdeploy.compare puts them side by side.
"""
from .case import Case, ParameterError, SIBoom
from .result import Caveat, Concern, Deployment, Errors, Failure, Histories, PostLock, Status

__all__ = ["Case", "SIBoom", "ParameterError", "Deployment", "Histories", "PostLock", "Status", "Failure",
           "Errors", "Caveat", "Concern"]
