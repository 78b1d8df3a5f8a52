"""Exudyn flexible multibody model of the deploying booms (ANCF cable elements).

``deploy(case, ...)`` gives a ``Deployment`` on the memo's tau with error bars (models/accuracy.py);
``spec``/``build_model``/``simulate`` are the builder API of the memo's case; any other
configuration is a ``boomdeploy.scenario.Scenario`` run by ``simulate_scenario`` (models/outputs.py)
on ``run_stages`` (models/stages.py) over its assembly (models/assembly.py); ``settings`` are the
tuned Exudyn solver settings (fixed steps, generalized-alpha, Newton tolerances scaled to the
residual's round-off) for one's own Exudyn scripts.  See docs/models.md.  The names below are
loaded on first use, so that ``boomdeploy.models.geometry`` (pure numpy, for any engine) loads
no Exudyn.
"""
from __future__ import annotations

from ..lazy import lazy

_LAZY = {"deploy": ".accuracy", "Accuracy": ".accuracy", "Discretisation": ".accuracy",
         **{name: ".build" for name in ("Latch", "Model", "Spec", "Units", "axial_factor_for", "build_model",
                                        "memo_scenario", "scenario_of", "si_scenario", "spec", "units")},
         "ScenarioResult": ".outputs", "simulate_scenario": ".outputs",
         "Run": ".stages", "EndReason": ".stages", "StagedRunFailure": ".stages", "run_stages": ".stages",
         "settings": ".solver", "simulate": ".memo"}

__all__ = ["deploy", "Accuracy", "Discretisation", "simulate", "spec", "build_model", "Spec", "Latch", "Model",
           "Units", "units", "axial_factor_for", "memo_scenario", "si_scenario", "scenario_of", "run_stages", "Run",
           "EndReason", "StagedRunFailure", "simulate_scenario", "ScenarioResult", "settings"]


__getattr__, __dir__ = lazy(__name__, _LAZY)
