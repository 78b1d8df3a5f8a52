"""A scenario: a hub and any number of booms, each with its root drive, lock-up and latch.

The memo's case (boomdeploy.case.Case) is one scenario: two equal booms on the y axis, preloaded
root springs, rigid latches at theta = pi/2 (``boomdeploy.models.memo_scenario``).  Any other
configuration is written here, in Python or in a TOML file (``read``/``write``/``loads``/``dumps``).

Units are the user's, consistent (SI, or the memo's scaled units L = EI = 1, omega_p = 1);
``Scales`` (boomdeploy.units, the Case's unit system too) says how outputs are made nondimensional
(time, length, moment).

Geometry (plane x, y; angles counter-clockwise from +x):
- the hub's frame has its origin at the hub's reference point and turns with the hub angle;
- a boom's root sits at ``root`` in the hub frame and points along ``direction`` (hub frame) at the
  start; it turns about its root in its ``sense`` (+1 counter-clockwise, -1 clockwise) by theta,
  measured *relative to the hub*; it locks up when theta reaches ``lock_angle`` (the memo's pi/2;
  0 means clamped from the start).  Root drive torques are in the theta sense.

Functions of time and laws are either Python callables or expression strings (the form a TOML
file holds) over the names listed in ``NAMES`` plus their variables, e.g.
``"0.4*(t**2/2 + (15/(2*pi))**2*(cos(2*pi*t/15) - 1)) if t <= 15 else 6*t - 45"``, evaluated in
floating point; each evaluation is timed (``Solver.law_time_limit``).  Parameter ranges:
docs/schema.md, "Scenario files".

The modules: ``laws`` (expressions, their whitelist and time limit), ``parts`` (hubs, drives,
latches and their registries HUBS, DRIVES, LATCHES), ``boom``, ``records`` (End, Solver,
Scenario), ``files`` (TOML) and ``results`` (a run's CSV and JSON files); every public name is
importable from here.
"""
from ..checks import ParameterError, nonnegative, positive, real
from ..units import MAGNITUDE, Scales, unit
from .boom import N_EL_MAX, ROOT_LIMIT, Boom
from .files import SCENARIO_FILE_LIMIT, dumps, from_dict, loads, read, to_dict, write
from .laws import (EXPRESSION_LIMIT, LAW_TIME_LIMIT, LAW_TIME_LIMIT_MAX, NAMES, Expression, LawFailure, ScenarioError,
                   evaluating, interrupt, law_time_limit)
from .parts import (ANGLE_LIMIT, DRIVES, HUBS, LATCHES, LAW_VARIABLES, REST, STOP_WIDTH_MIN, BoomState, Drive,
                    FixedHub, FreeHub, GuidedHub, Hub, LawDrive, Latch, NoDrive, NoLatch, PrescribedHub, RigidLatch,
                    SpringDrive, SpringLatch, StopDrive, TorqueDrive, vector)
from .records import EVENTS, METHODS, End, Scenario, Solver
from .results import ScenarioFiles, scenario_record, write_scenario

__all__ = ["ANGLE_LIMIT", "Boom", "BoomState", "DRIVES", "Drive", "EVENTS", "EXPRESSION_LIMIT", "End", "Expression",
           "FixedHub", "FreeHub", "GuidedHub", "HUBS", "Hub", "LATCHES", "LAW_TIME_LIMIT", "LAW_TIME_LIMIT_MAX",
           "LAW_VARIABLES", "Latch", "LawDrive", "LawFailure", "MAGNITUDE", "METHODS", "NAMES", "N_EL_MAX", "NoDrive",
           "NoLatch", "ParameterError", "PrescribedHub", "REST", "ROOT_LIMIT", "RigidLatch", "SCENARIO_FILE_LIMIT",
           "STOP_WIDTH_MIN", "Scales", "Scenario", "ScenarioError", "ScenarioFiles", "Solver", "SpringDrive",
           "SpringLatch", "StopDrive", "TorqueDrive", "dumps", "evaluating", "from_dict", "interrupt",
           "law_time_limit", "loads", "nonnegative", "positive", "read", "real", "scenario_record", "to_dict", "unit",
           "vector", "write", "write_scenario"]
