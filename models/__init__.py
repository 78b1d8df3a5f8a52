"""Exudyn flexible multibody model of the deploying booms (ANCF cable elements).

``deploy(case, ...)`` gives a ``Deployment`` on the memo's tau with error bars (models/accuracy.py);
``spec``/``build_model``/``simulate`` are the builder API for scenarios of one's own (see
docs/models.md).
"""
from .accuracy import Accuracy, Discretisation, deploy
from .build import Latch, Model, Spec, Units, axial_factor_for, build_model, memo_scenario, scenario_of, spec, units
from .run import Run, run_stages, simulate

__all__ = ["deploy", "Accuracy", "Discretisation", "simulate", "spec", "build_model", "Spec", "Latch", "Model",
           "Units", "units", "axial_factor_for", "memo_scenario", "scenario_of", "run_stages", "Run"]
