"""The staged run of a scenario: deployment until a boom reaches its lock angle relative to the
hub (located to full precision, models/lockup.py), its latch, the next stage ..., until the
scenario's end.  A run is a ``StagedRun`` (its state between stages), what it recorded a ``Run``
of ``Stage`` records (one ``BoomRecord`` per boom, a ``HubRecord``), why it ended an
``EndReason``; a breakdown raises ``StagedRunFailure``, which carries the Run up to there.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from typing import NamedTuple

import exudyn as exu
import numpy as np

from .. import scenario as S
from ..case import ParameterError
from ..result import Failure, LockUp, RunFailure, check_lock_rate

from . import assembly as A
from .lockup import LOCK_RESOLUTION, SIMULTANEOUS, RootAngles, crossing_test, latch, locate, state
from .solver import StepWatch, check_verlet_step, mass_matrix, settings, time_word, user_step
from .start import set_pendulum_start_acceleration, start_state

_BLOW_UP = 1e3          # |coordinate| / L beyond which the motion has blown up


class EndReason(str, Enum):
    """Why a staged run ended; each member carries its ``message``.  A str: a run's ``ended``
    still equals the word it was before the enumeration ("event", "end-time", ...)."""

    END_TIME = "end-time", "the run reached its end time"
    EVENT = "event", "the end event came, and the time after it ran out"
    NO_LOCKUP = "no-lockup", "the end event did not come by the end time"
    STOPPED = "stopped", "the user's on_step returned False"
    FAILED = "failed", "the run broke down (its failure says why)"

    def __new__(cls, value: str, message: str):
        member = str.__new__(cls, value)
        member._value_ = value
        member.message = message
        return member


class StepState(NamedTuple):
    """The state a run kept at one instant: its stage, t, and the ODE2 coordinates q and rates v
    (displacements from the reference)."""

    stage: int
    t: float
    q: np.ndarray
    v: np.ndarray


@dataclass(frozen=True, eq=False)
class BoomRecord:
    """One boom's sensor rows over a stage, each row (t, values...): the root node's coordinates
    and rates and the tip node's (displacements from the reference: x, y, slope_x, slope_y),
    the curvature at the root of the first element (Exudyn's CurvatureLocal) and the latch's
    TorqueLocal (None: nothing engages)."""

    root: np.ndarray
    root_t: np.ndarray
    tip: np.ndarray
    curvature: np.ndarray
    lock: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class HubRecord:
    """The hub's (x, y, angle) and their rates over a stage, rows (t, values...)."""

    pose: np.ndarray
    rate: np.ndarray


@dataclass(frozen=True, eq=False)
class Records:
    """Every sensor's rows of one solve: one BoomRecord per boom (in the scenario's order) and the
    hub's (None for a fixed hub)."""

    booms: tuple
    hub: HubRecord | None

    @property
    def first(self) -> np.ndarray:
        return self.booms[0].root if self.hub is None else self.hub.pose

    def drop_last(self) -> "Records":
        def cut(r):
            return type(r)(**{k: None if x is None else x[:-1] for k, x in vars(r).items()})
        return Records(tuple(cut(b) for b in self.booms), None if self.hub is None else cut(self.hub))


def read_sensors(model: A.Model) -> Records:
    """Every sensor's record of the last solve (Exudyn keeps only that one)."""
    get = model.mbs.GetSensorStoredData
    hub = None if not model.hub_sensors else HubRecord(**{n: np.array(get(s)) for n, s in model.hub_sensors.items()})
    return Records(tuple(BoomRecord(**{n: np.array(get(s)) for n, s in b.sensors.items()}) for b in model.booms), hub)


def _with_row(rows: np.ndarray, t: float, values) -> np.ndarray:
    return np.vstack([rows, [t, *values]])


def appended(model: A.Model, rec: Records, t, q, v, solved: bool) -> Records:
    """The rows of state (q, v) at t added to a stage's records (the located lock-up).  The latch
    torque (a rigid latch's is a constraint reaction, not a function of the state) and, with it,
    the root curvature sensor's row are the last rows of the last solve where that solve ended at
    the located state (``solved``, locate's final step), else the stage's last rows (h* = 0: the
    located state is the start of the step, already recorded)."""
    def last(b, name):
        rows = getattr(rec.booms[b.index], name)
        row = np.asarray(model.mbs.GetSensorStoredData(b.sensors[name])[-1]) if solved else rows[-1]
        return _with_row(rows, t, row[1:])

    booms = []
    for b, r in zip(model.booms, rec.booms):
        i0, it = model.node_indices(b.nodes[0]), model.node_indices(b.nodes[-1])
        booms.append(BoomRecord(root=_with_row(r.root, t, q[i0]), root_t=_with_row(r.root_t, t, v[i0]),
                                tip=_with_row(r.tip, t, q[it]), curvature=last(b, "curvature"),
                                lock=None if r.lock is None else last(b, "lock")))
    hub = None
    if rec.hub is not None:
        pose, rate = model.hub_pose(q, v)
        hub = HubRecord(pose=_with_row(rec.hub.pose, t, pose), rate=_with_row(rec.hub.rate, t, rate))
    return Records(tuple(booms), hub)


@dataclass(frozen=True, eq=False)
class Stage:
    """The sensor records of one stage of a run (between lock-ups), from t0 to t1; ``locked``: the
    booms locked during it."""

    t0: float
    t1: float
    locked: frozenset
    records: Records

    @property
    def booms(self) -> tuple:
        return self.records.booms

    @property
    def hub(self) -> HubRecord | None:
        return self.records.hub

    @property
    def data(self) -> dict:
        """The records keyed "hub.pose", "hub.rate", "<boom>.root", ... (deprecated view, issue 23:
        read ``booms`` and ``hub``)."""
        out = {} if self.hub is None else {"hub.pose": self.hub.pose, "hub.rate": self.hub.rate}
        for i, b in enumerate(self.booms):
            out.update({f"{i}.{k}": x for k, x in vars(b).items() if x is not None})
        return out


@dataclass(frozen=True, eq=False)
class Run:
    """What a staged run recorded: its stages, the lock-ups in order, why it ended, and counts
    (reduced_steps, latch_energy_lost, kinetic_energy_lock per lock-up, and at the first lock-up
    lockup_residual and lockup_last_step)."""

    stages: tuple
    lockups: tuple
    ended: EndReason
    info: dict


class StagedRunFailure(RunFailure):
    """A staged run that broke down: its Failure and reason, and ``partial``, the Run up to there
    (its last stage cut where the run broke)."""

    def __init__(self, failure: Failure, reason: str, partial: Run):
        super().__init__(failure, reason)
        self.partial = partial


class StagedRun:
    """One run of a model through its stages (``run_stages`` says what each argument means); its
    state between stages: the time, the booms locked, the root angles followed, the stages and
    lock-ups so far, and ``records``, the sensor rows of the stage in progress (where it breaks)."""

    def __init__(self, model: A.Model, *, dt: float, spectral_radius: float, end: S.End, deadline: float,
                 states: list | None, on_step):
        self.model, self.dt, self.spectral_radius, self.end = model, dt, spectral_radius, end
        self.deadline, self.states, self.on_step = deadline, states, on_step
        model.set_deployed(locked=False)
        self.q, v = start_state(model)
        model.set_initial(self.q, v, fresh=True)
        if model.scenario.solver.explicit:
            check_verlet_step(model, dt)
        else:
            set_pendulum_start_acceleration(model)
        self.locked = {b.index for b in model.booms if b.boom.clamped}
        self.angles = RootAngles(model, self.q, v)
        self.stages, self.lockups, self.records = [], [], None
        self.info = {"reduced_steps": 0, "latch_energy_lost": 0.0, "kinetic_energy_lock": []}
        self.t, self.t_stop, self.from_rest, self.ended, self.blown = 0.0, end.time, True, None, False
        self.tips = np.array([model.node_indices(b.nodes[-1])[:2] for b in model.booms]).ravel()
        self.limits = np.repeat([_BLOW_UP * b.boom.length for b in model.booms], 2)

    def pending(self) -> list:
        """The booms still to lock (a free one never does)."""
        return [b for b in self.model.booms if b.index not in self.locked and not b.boom.free]

    def run(self) -> Run:
        while True:
            try:
                ended = self._stage()
            except RunFailure as err:
                raise StagedRunFailure(err.failure, err.reason, self._so_far()) from None
            if ended is not None:
                return Run(stages=tuple(self.stages), lockups=tuple(self.lockups), ended=ended, info=self.info)

    def _so_far(self) -> Run:
        """The Run up to a breakdown, its last stage from the records of the stage in progress."""
        stages = list(self.stages)
        if self.records is not None and len(self.records.first):
            stages.append(Stage(self.t, float(self.records.first[-1, 0]), frozenset(self.locked), self.records))
        return Run(stages=tuple(stages), lockups=tuple(self.lockups), ended=EndReason.FAILED, info=self.info)

    def _close(self, t1: float, records: Records) -> None:
        self.stages.append(Stage(self.t, t1, frozenset(self.locked), records))
        self.records = None

    def _stage(self) -> EndReason | None:
        """One stage: solve to t_stop or to the step that crossed a lock angle, then locate and
        latch.  Why the run ends, or None: the next stage."""
        waiting = self.pending()
        self.records = None
        watch = self._solve(waiting)
        data = self.records = read_sensors(self.model)
        if watch.timeout:
            raise RunFailure(Failure.WALL_CLOCK, watch.stopped_at())
        if self.blown:
            raise RunFailure(Failure.BLOW_UP,
                             f"motion blew up (|coordinate| > {_BLOW_UP} L) near t = {watch.t_last:.4g}")
        if watch.user_stop:
            self._close(watch.t_last, data)
            return EndReason.STOPPED
        q1, v1 = state(self.model, exu.ConfigurationType.Current)
        if not waiting or self.angles.gap(self.model, waiting, q1, v1) < 0:   # reached t_stop
            self._close(self.t_stop, data)
            return self.ended or (EndReason.NO_LOCKUP if waiting and self.end.event is not None else
                                  EndReason.END_TIME)
        return self._lock_up(waiting, data)

    def _solve(self, waiting: list) -> StepWatch:
        """Exudyn's solve of the stage from t to t_stop, stopped after the first step that crossed
        a lock angle of ``waiting`` (that step is redone) or blew up."""
        model, states = self.model, self.states
        sd = model.mbs.systemData
        if states is not None:
            states.append(StepState(len(self.stages), self.t, np.array(self.q), np.array(model.coordinates()[1])))
        crossed = crossing_test(model, waiting, self.angles)
        self.blown = False

        def go_on(qn):          # once per step: plain ndarray methods, not numpy's wrapper functions
            if not (np.abs(qn[self.tips]) < self.limits).all():
                self.blown = True
                return False
            # Exudyn calls the post-step function once at the start of a solve too: that state is
            # the one recorded above, and a second copy would shift the latch sensor's rows by one
            if states is not None and not (states[-1].stage == len(self.stages) and states[-1].t == sd.GetTime()):
                states.append(StepState(len(self.stages), sd.GetTime(), qn.copy(), np.array(sd.GetODE2Coordinates_t())))
            return not crossed(qn)

        watch = StepWatch(model, self.dt, self.t_stop, self.deadline, go_on, self.on_step, restart=bool(self.stages))
        try:
            watch.solve(model, settings(self.dt, self.t, self.t_stop, self.spectral_radius, scenario=model.scenario,
                                        from_rest=self.from_rest))
        except RunFailure as err:
            self.records = read_sensors(model)
            if not np.all(np.abs(np.asarray(sd.GetODE2Coordinates())) < _BLOW_UP * max(
                    b.boom.length for b in model.booms)):
                err = RunFailure(Failure.BLOW_UP, f"motion blew up (|coordinate| > {_BLOW_UP} L): {err.reason}")
            raise err from None
        finally:
            self.info["reduced_steps"] += watch.reduced
        return watch

    def _lock_up(self, waiting: list, data: Records) -> EndReason | None:
        """Redo the step that crossed from its start state, landing on the first crossing; record
        the lock-ups there and latch.  Why the run ends, or None: the next stage."""
        model, end = self.model, self.end
        data = self.records = data.drop_last()
        q_n, v_n = state(model, exu.ConfigurationType.StartOfStep)
        t_n = float(data.booms[0].root[-1, 0]) if len(data.booms[0].root) else self.t
        h_star, q, v = locate(model, self.angles, q_n, v_n, t_n, self.dt, self.spectral_radius, waiting)
        t_lock = t_n + h_star
        if self.states is not None:
            self.states[-1] = StepState(len(self.stages), t_lock, q, v)
        now = [b for b in waiting if self.angles.gap(model, [b], q, v) >= -SIMULTANEOUS]
        self._close(t_lock, appended(model, data, t_lock, q, v, solved=h_star > 0))
        for b in now:
            self._record_lockup(b, t_lock, h_star, q, v)
        if self.on_step is not None and not user_step(self.on_step, model.mbs, t_lock, time_word(model)):
            return EndReason.STOPPED    # the located state is current
        self._latch(now, t_lock, q, v)
        if end.event == "first-locked" or (end.event == "all-locked" and not self.pending()):
            self.ended, self.t_stop = EndReason.EVENT, t_lock + end.after
            if end.after == 0:
                return EndReason.EVENT
        return None

    def _record_lockup(self, b: A.BoomItems, t_lock: float, h_star: float, q, v) -> None:
        theta, theta_dot = self.model.root_angle(b, q, v)
        self.lockups.append(LockUp(boom=b.index, time=t_lock, theta_dot=theta_dot,
                                   w=self.model.tip_deflection(b, q, theta)))
        self.info.setdefault("lockup_residual", self.angles.at(b, theta) - b.boom.lock_angle)
        self.info.setdefault("lockup_last_step", h_star)
        check_lock_rate(theta_dot, LOCK_RESOLUTION, f"boom {b.index}'s lock angle {b.boom.lock_angle:.6g}")

    def _latch(self, now: list, t_lock: float, q, v) -> None:
        """Latch the booms ``now`` at the located state (q, v): the next stage starts there, with
        the velocities after the latch's jump."""
        model = self.model
        ss = settings(self.dt, t_lock, t_lock + 1.0, self.spectral_radius, scenario=model.scenario)
        self.info["kinetic_energy_lock"].append(0.5 * float(v @ (mass_matrix(model) @ v)))
        v_plus, e_lost = latch(model, q, v, ss, now)
        self.info["latch_energy_lost"] += e_lost
        self.locked |= {b.index for b in now}
        self.angles.keep(model, self.pending(), q, v)   # the located state is the next stage's start
        model.set_initial(q, v_plus)
        self.t, self.from_rest, self.q = t_lock, False, q


def run_stages(model: A.Model, *, dt: float | None = None, spectral_radius: float | None = None,
               end: S.End | None = None, deadline: float = math.inf, states: list | None = None,
               on_step=None) -> Run:
    """Run a scenario from its start state through every stage: deployment until a boom reaches
    its lock angle relative to the hub (located to full precision), its latch, the next stage ...,
    until ``end``.  dt, spectral_radius, end: None takes the scenario's.  states: a list that
    receives a StepState (stage, t, q, v) of every step (and of each stage's start and located end; the
    velocities before a latch's jump end a stage, those after it start the next).
    StagedRunFailure where it breaks down (``partial``: the Run so far).

    on_step: the user's own post-step function ``on_step(mbs, t)`` (Exudyn's signature; the run
    owns Exudyn's post-step hook, so a function set with ``mbs.SetPostStepUserFunction`` is
    replaced: pass it here instead).  It is called once per instant the run keeps, with the
    system in that state: at t = 0 (as Exudyn does), after every step of every stage, and at each
    located lock-up (before the latch's jump); never for the trial steps that locate a lock-up,
    a step that is redone, nor the restart after a latch.  Returning False ends the run there
    (EndReason.STOPPED); None or True goes on."""
    if on_step is not None and not callable(on_step):
        raise ParameterError(f"on_step must be a function on_step(mbs, t), got {on_step!r}")
    sc = model.scenario
    return StagedRun(model, dt=sc.dt if dt is None else dt, end=sc.end if end is None else end,
                     spectral_radius=sc.solver.spectral_radius if spectral_radius is None else spectral_radius,
                     deadline=deadline, states=states, on_step=on_step).run()
