"""Exudyn flexible multibody model of the deploying booms (ANCF cable elements).

``deploy(case, ...)`` gives a ``Deployment`` on the memo's tau with error bars (models/accuracy.py);
``spec``/``build_model``/``simulate`` are the builder API of the memo's case; any other
configuration is a ``boomdeploy.scenario.Scenario`` run by ``simulate_scenario`` (models/outputs.py)
on ``run_stages`` (models/run.py) over its assembly (models/assembly.py); ``settings`` are the
tuned Exudyn solver settings (fixed steps, generalized-alpha, Newton tolerances scaled to the
residual's round-off) for one's own Exudyn scripts.  See docs/models.md.
"""
from .accuracy import Accuracy, Discretisation, deploy
from .build import (Latch, Model, Spec, Units, axial_factor_for, build_model, memo_scenario, scenario_of, si_scenario,
                    spec, units)
from .outputs import ScenarioResult, simulate_scenario
from .run import Run, run_stages, settings, simulate

__all__ = ["deploy", "Accuracy", "Discretisation", "simulate", "spec", "build_model", "Spec", "Latch", "Model",
           "Units", "units", "axial_factor_for", "memo_scenario", "si_scenario", "scenario_of", "run_stages", "Run",
           "simulate_scenario", "ScenarioResult", "settings"]
