"""The MuJoCo chain: the memo's half model as rigid segments with elastic hinges, its MJCF,
its stepping to the lock-up instant, the latch and the locked vibration (the physics; the engine
shell around it, options, cost and the run's status, is compare/engines/mujoco.py).

Model (scaled units as models/build.py: L = EI = 1, kbar = k, boom mass k / H1, so omega_p = 1 and
MuJoCo's time *is* tau; lengths are over L, moments over EI/L):

- the boom is N + 1 rigid segments, half segments of length l/2 at root and tip and N - 1 of
  length l = L/N between, joined by N elastic hinges at s = (i - 1/2) l with stiffness EI/l.  The
  hinge angle q_i is the curvature times l, so the strain energy sum (EI/l) q_i^2 / 2 is the
  midpoint rule of int EI kappa^2 / 2 ds: the chain converges to the inextensible Euler-Bernoulli
  beam (geometrically exact, large rotations) with error ~ 1/N^2 once N resolves the layer the
  root spring bends at large k.  Each segment is a uniform rod (mass rho len, inertia
  rho len^3/12); the tip mass is a point at s = L;
- the root hinge (axis -z, so a positive angle turns +y towards +x: the memo's theta) carries the
  preloaded spring-damper T = kbar (pi/2 - theta) - c theta_dot as MuJoCo's joint stiffness with
  springref = pi/2 and joint damping c = 2 zeta kbar (zeta = c omega_p / (2 kbar), errata E1);
- the hub: fixed (m_R = inf), or a body of the half hub mass on a slide joint along y (the half
  model's hub is guided in y and does not rotate);
- RK4 with a fixed step.  The total energy (springs + kinetic) may only fall (the damper takes,
  the springs keep): a growth of more than ENERGY_GROWTH, or MuJoCo's bad-acceleration reset
  inside the steps, is an ``UnstableStep``, so an unstable step never passes as an answer.

Why the segment chain and not MuJoCo's 1-D flex with elasticity: the chain is core MuJoCo
(hinges, passive stiffness) with a known discretisation (the midpoint rule above, error
~ 1/N^2, checked by bench/convergence_mujoco.py), its hinge angles give the root moment directly,
and the root lock is a change of joints; a flex's bending model and its plasticity-free lock
would have to be validated first, and its internal forces are not exposed as simply.

Lock-up: after the first step that ends with theta >= pi/2, that step is redone from its start
state with the step size that lands on theta = pi/2 (Brent's method on h, ~1e-13), RK4 having no
history to reset.  The latch is rigid and perfectly plastic (boomdeploy/impact.py, as every
engine's): the velocities jump to v+ = v - M^-1 e (e' M^-1 e)^-1 e' v with e the root hinge's
row, then the boom vibrates on a model whose root segment is welded to the hub at theta = pi/2.
M_R(0) / (EI/L) is extrapolated from the two hinges nearest the root, M(0) = (3 M(l/2) -
M(3l/2)) / 2 with M(s_i) = -q_i EI/l (second order, like the chain).  The post-lock window is post_lock_periods periods of the locked
chain's own first flexible mode.

MuJoCo warns instead of failing: on a bad acceleration it resets the state and goes on.  Every
warning counter is read after each recorded sample; any warning makes the run fail.
"""
from __future__ import annotations

import math
import time
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

from ...case import Case
from ...impact import plastic_impact
from ...result import Failure, Histories, PostLock, RunFailure

POST_LOCK_STABILITY = 0.1   # post-lock-up step: dt omega_max at most this, or the deployment's dt where larger;
                            # measured at k = 10, m_T = 2, N = 10: M_R_peak within 3e-7 of dt = 1e-4 (0.25: 0.4 %
                            # off and 6 % of the energy lost to RK4 over the window)
BLOW_UP = 1e3          # |w/L| beyond this: the motion blew up


def mjcf(case: Case, n: int, dt: float, locked: bool) -> str:
    """MJCF of the half model: scaled units, angles in radians (MJCF reads degrees otherwise)."""
    m_boom = case.k / case.H1
    l = 1.0 / n
    lengths = [l / 2] + [l] * (n - 1) + [l / 2]

    def rod(length):
        m = m_boom * length
        i = max(m * length**2 / 12.0, 1e-12)
        return f'<inertial pos="0 {length / 2!r} 0" mass="{m!r}" diaginertia="{i!r} {i!r} {i!r}"/>'

    def chain(j: int) -> str:
        body = f'<body name="s{j}" pos="0 {lengths[j - 1] if j else 0.0!r} 0">'
        if j:
            body += f'<joint name="q{j}" type="hinge" axis="0 0 -1" stiffness="{n!r}"/>'   # EI/l = N
        if j == 0 and not locked:
            body = (f'<body name="s0" pos="0 0 0"><joint name="theta" type="hinge" axis="0 0 -1" '
                    f'stiffness="{case.k!r}" springref="{math.pi / 2!r}" damping="{2 * case.zeta * case.k!r}"/>')
        elif j == 0:
            body = f'<body name="s0" pos="0 0 0" euler="0 0 {-math.pi / 2!r}">'      # welded at pi/2
        body += rod(lengths[j])
        if j == 0:
            body += '<site name="root" pos="0 0 0"/>'
        if j < n:
            return body + chain(j + 1) + "</body>"
        tip = case.m_T * m_boom
        if tip > 0:
            body += (f'<body name="tip" pos="0 {lengths[j]!r} 0"><inertial pos="0 0 0" mass="{tip!r}" '
                     f'diaginertia="{1e-12 * tip!r} {1e-12 * tip!r} {1e-12 * tip!r}"/></body>')
        return body + f'<site name="tip" pos="0 {lengths[j]!r} 0"/></body>'

    boom = chain(0)
    if not case.fixed_hub:
        m_hub = case.m_R * m_boom
        boom = (f'<body name="hub"><joint name="v" type="slide" axis="0 1 0"/><inertial pos="0 0 0" '
                f'mass="{m_hub!r}" diaginertia="{m_hub!r} {m_hub!r} {m_hub!r}"/>{boom}</body>')
    return (f'<mujoco model="boomdeploy half model"><compiler angle="radian"/>'
            f'<option timestep="{dt!r}" integrator="RK4" gravity="0 0 0">'
            '<flag contact="disable" energy="enable"/></option>'
            f'<worldbody>{boom}</worldbody></mujoco>')


@dataclass(frozen=True)
class Chain:
    """A compiled MuJoCo model of one case and where its coordinates are."""

    model: object
    data: object
    case: Case
    n: int
    locked: bool

    @classmethod
    def build(cls, case: Case, n: int, dt: float, locked: bool = False) -> "Chain":
        import mujoco

        m = mujoco.MjModel.from_xml_string(mjcf(case, n, dt, locked))
        return cls(m, mujoco.MjData(m), case, n, locked)

    def qpos_index(self, joint: str) -> int:
        return int(self.model.joint(joint).qposadr[0])

    def dof_index(self, joint: str) -> int:
        return int(self.model.joint(joint).dofadr[0])

    def mass_matrix(self) -> np.ndarray:
        import mujoco

        mujoco.mj_forward(self.model, self.data)
        M = np.zeros((self.model.nv, self.model.nv))
        mujoco.mj_fullM(self.model, self.data, M)   # MuJoCo 4 signature (m, d, dst)
        return M

    def frequencies(self) -> np.ndarray:
        """Natural frequencies [per tau] of the chain straight (at its reference pose), ascending.

        At the straight pose the springs' stiffness is diagonal in the joint angles (K = diag of
        the joints' stiffness); geometric stiffness is zero without preload."""
        from scipy.linalg import eigh

        d = self.data
        saved = d.qpos.copy(), d.qvel.copy()
        d.qpos[:] = self.model.qpos0
        d.qvel[:] = 0.0
        M = self.mass_matrix()
        K = np.zeros_like(M)
        for j in range(self.model.njnt):
            K[self.model.jnt_dofadr[j], self.model.jnt_dofadr[j]] = self.model.jnt_stiffness[j]
        d.qpos[:], d.qvel[:] = saved
        return np.sqrt(np.abs(eigh(K, M, eigvals_only=True)))

    def warnings(self) -> list[str]:
        """MuJoCo's warnings so far (it resets the state on a bad acceleration and only warns)."""
        import mujoco

        return [f"{mujoco.mjtWarning(i).name} x{w.number}" for i, w in enumerate(self.data.warning) if w.number]

    def sites(self):
        """Root and tip positions (x, y) at the current state."""
        import mujoco

        mujoco.mj_kinematics(self.model, self.data)
        return self.data.site("root").xpos[:2].copy(), self.data.site("tip").xpos[:2].copy()


def outputs(ch: Chain, qpos: np.ndarray):
    """theta, v/L, w/L of states ``qpos`` (rows: states; fields of the deploying chain).

    w = (r_tip - r_root) . e2(theta), e2 = (-cos theta, sin theta), the transverse unit vector of
    the root tangent (models/build.py).  Segment j points along the root tangent turned clockwise
    by psi_j = q_1 + ... + q_j, so w = -sum_j len_j sin psi_j (checked against MuJoCo's own site
    positions in tests/test_mujoco.py)."""
    qpos = np.atleast_2d(qpos)
    theta = qpos[:, ch.qpos_index("theta")]
    v = np.zeros_like(theta) if ch.case.fixed_hub else qpos[:, ch.qpos_index("v")]
    q = qpos[:, [ch.qpos_index(f"q{j}") for j in range(1, ch.n + 1)]]
    l = 1.0 / ch.n
    lengths = np.array([l] * (ch.n - 1) + [l / 2])
    w = -(np.sin(np.cumsum(q, axis=1)) @ lengths)
    return theta, v, w


class States:
    """MuJoCo's physics state vectors (time, qpos, qvel), as mj_getState and rollout write them."""

    def __init__(self, ch: Chain):
        import mujoco

        self.spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
        m = ch.model
        self.size = mujoco.mj_stateSize(m, self.spec)
        self.qpos = slice(1, 1 + m.nq)
        self.qvel = slice(1 + m.nq, 1 + m.nq + m.nv)
        self.ch = ch

    def get(self) -> np.ndarray:
        import mujoco

        out = np.empty(self.size)
        mujoco.mj_getState(self.ch.model, self.ch.data, out, self.spec)
        return out

    def set(self, state: np.ndarray) -> None:
        import mujoco

        mujoco.mj_setState(self.ch.model, self.ch.data, state, self.spec)

    def roll(self, state: np.ndarray, nstep: int) -> np.ndarray:
        """The states after each of nstep steps from ``state`` (nstep x size), in MuJoCo's C loop."""
        from mujoco import rollout

        out, _ = rollout.rollout(self.ch.model, self.ch.data, state[None], nstep=nstep)
        return out[0]


def _step_to(ch: Chain, S: States, start: np.ndarray, h: float) -> float:
    """One RK4 step of size h from state ``start``; theta - pi/2 after it."""
    import mujoco

    S.set(start)
    dt = ch.model.opt.timestep
    ch.model.opt.timestep = h
    try:
        mujoco.mj_step(ch.model, ch.data)
    finally:
        ch.model.opt.timestep = dt
    return float(ch.data.qpos[ch.qpos_index("theta")]) - math.pi / 2


class UnstableStep(RunFailure):
    """The energy grew: the step is too large for the moving chain (its top frequency at rest,
    which sets the default step, underestimates it at large deflection)."""


def energy(ch: Chain, S: "States", states: np.ndarray) -> np.ndarray:
    """Kinetic plus spring energy of each state (MuJoCo's own, with the energy flag on).  The
    joint damping only dissipates and the springs are conservative, so this never grows on a
    true trajectory: growth is an unstable step (an RK4 instability grows exponentially)."""
    import mujoco

    scratch = mujoco.MjData(ch.model)
    out = np.empty(len(states))
    for i, x in enumerate(states):
        mujoco.mj_setState(ch.model, scratch, x, S.spec)
        mujoco.mj_forward(ch.model, scratch)
        out[i] = scratch.energy[0] + scratch.energy[1]
    return out


ENERGY_GROWTH = 1e-4   # relative growth of the energy that counts as an unstable step: RK4's own
                       # fluctuation at large deflection is ~3e-5 (k = 10, post-lock), an instability
                       # grows exponentially and passes this within a few steps


def _check(ch: Chain, where: str, hist=None, kind: type[RunFailure] = RunFailure) -> None:
    found = ch.warnings()
    if found:
        raise kind(Failure.SOLVER, f"MuJoCo warned {', '.join(found)} {where} (it resets the state on a "
                                         "bad acceleration): the step dt is too large or the motion blew up", hist)


CHUNK = 2000           # steps per rollout call


def deploy_phase(ch: Chain, tau_max: float, dtau_out: float, deadline: float):
    """From rest to the lock-up instant: (Histories, state at lock-up or None), or RunFailure."""
    from scipy.optimize import brentq

    S = States(ch)
    dt = ch.model.opt.timestep
    every = max(1, int(round(dtau_out / dt)))
    i_theta = ch.qpos_index("theta")
    state = S.get()
    samples = [state]
    e0 = float(energy(ch, S, state[None])[0])
    n_steps, done = int(math.ceil(tau_max / dt)), 0
    while done < n_steps:
        states = S.roll(state, min(CHUNK, n_steps - done))
        theta = states[:, S.qpos][:, i_theta]
        bad = ~np.all(np.isfinite(states), axis=1)
        crossed = np.flatnonzero(theta >= math.pi / 2)
        end = min(crossed[0] if crossed.size else len(states), np.flatnonzero(bad)[0] if bad.any() else len(states))
        idx = np.arange(done + 1, done + end + 1)
        new = states[:end][idx % every == 0]
        samples += list(new)
        hist = _histories(ch, S, samples)
        grown = np.flatnonzero(energy(ch, S, new) > e0 * (1 + ENERGY_GROWTH)) if len(new) else []
        if len(grown):
            raise UnstableStep(Failure.BLOW_UP, f"the energy grew by more than {ENERGY_GROWTH:g} of its start at tau = "
                                              f"{new[grown[0], 0]:.6g} (the springs keep it and the damper only takes "
                                              "it): the RK4 step dt is unstable for this chain, take a smaller dt",
                             hist)
        # a bad acceleration inside the steps is the step's instability (measured: N = 80, k = 10 at
        # dt omega_max = 0.25 reset at tau = 6e-4, ran at half that step), so the default step is halved
        _check(ch, f"in the steps from tau = {state[0]:.6g}", hist, UnstableStep)
        if bad.any() and (not crossed.size or np.flatnonzero(bad)[0] < crossed[0]) \
                or np.max(np.abs(hist.w)) > BLOW_UP:
            raise RunFailure(Failure.BLOW_UP, f"the motion blew up (|w/L| > {BLOW_UP:g} or not finite) before "
                                              f"tau = {states[end - 1, 0] if end else state[0]:.6g}", hist)
        if crossed.size:
            start = states[crossed[0] - 1] if crossed[0] else state
            f = lambda h: _step_to(ch, S, start, h)  # noqa: E731
            if f(dt) < 0:
                raise RunFailure(Failure.LOCKUP_LOST, "the lock-up crossing was lost when its step was redone", hist)
            f(brentq(f, 1e-12 * dt, dt, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=80))
            _check(ch, "in the lock-up step", hist)
            lock = S.get()
            if samples[-1][0] >= lock[0]:      # a crossing right at a sample's time: keep the crossing
                samples.pop()
            return _histories(ch, S, samples + [lock]), lock
        state = states[-1]
        done += len(states)
        if time.perf_counter() > deadline:
            raise RunFailure(Failure.WALL_CLOCK, f"wall-clock limit reached at tau = {state[0]:.6g}", hist)
    return _histories(ch, S, samples), None


def _histories(ch: Chain, S: States, samples) -> Histories:
    a = np.array(samples)
    theta, v, w = outputs(ch, a[:, S.qpos])
    return Histories(tau=a[:, 0].copy(), theta=theta, v=v, w=w)


def latch(ch: Chain, S: States, lock: np.ndarray) -> tuple[np.ndarray, float]:
    """Perfectly plastic rigid latch at state ``lock``: (velocities after it, kinetic energy lost)."""
    S.set(lock)
    v = lock[S.qvel]
    e = np.zeros((1, len(v)))
    e[0, ch.dof_index("theta")] = 1.0                 # the latch stops the root hinge
    return plastic_impact(ch.mass_matrix(), e, v)


def root_moment(ch: Chain, qpos: np.ndarray) -> np.ndarray:
    """M_R(0) / (EI/L) of states ``qpos`` (rows) from the two hinges nearest the root:
    M(s_i) = -q_i EI/l (q_i turns clockwise, W'' counter-clockwise), extrapolated to s = 0 to
    second order, M(0) = (3 M(l/2) - M(3l/2)) / 2."""
    qpos = np.atleast_2d(qpos)
    q1, q2 = qpos[:, ch.qpos_index("q1")], qpos[:, ch.qpos_index("q2")]
    return -ch.n * (1.5 * q1 - 0.5 * q2)


def post_lock_phase(case: Case, n: int, dt: float, deployed: Chain, lock: np.ndarray, periods: float,
                    deadline: float) -> PostLock:
    """The locked chain from the latch over ``periods`` periods of its first flexible mode."""
    S0 = States(deployed)
    v_plus, lost = latch(deployed, S0, lock)
    ch = Chain.build(case, n, dt, locked=True)
    S = States(ch)
    keep_q = [i for i in range(deployed.model.nq) if i != deployed.qpos_index("theta")]
    keep_v = [i for i in range(deployed.model.nv) if i != deployed.dof_index("theta")]
    ch.data.time, ch.data.qpos[:], ch.data.qvel[:] = lock[0], lock[S0.qpos][keep_q], v_plus[keep_v]
    omega = ch.frequencies()
    omega_1 = float(omega[omega > 1e-6 * omega[-1]][0])
    window = periods * 2 * math.pi / omega_1
    # the vibration needs no finer step than POST_LOCK_STABILITY / omega_max (the deployment's step,
    # where that is larger): long windows at large k would cost 10x otherwise
    steps = int(math.ceil(window / max(dt, POST_LOCK_STABILITY / float(omega[-1]))))
    ch.model.opt.timestep = window / steps
    state = S.get()
    e0 = float(energy(ch, S, state[None])[0])
    parts = [root_moment(ch, state[S.qpos])]
    done = 0
    while done < steps:
        states = S.roll(state, min(10 * CHUNK, steps - done))
        _check(ch, "after lock-up")
        if not np.all(np.isfinite(states)) or np.any(energy(ch, S, states[::50]) > e0 * (1 + ENERGY_GROWTH)):
            raise RunFailure(Failure.BLOW_UP, "post-lock-up motion is not finite or its energy grew (unstable step)")
        parts.append(root_moment(ch, states[:, S.qpos]))
        state, done = states[-1], done + len(states)
        if time.perf_counter() > deadline:
            raise RunFailure(Failure.WALL_CLOCK, "post-lock-up: wall-clock limit reached")
    M_R = np.concatenate(parts)
    tau = lock[0] + np.linspace(0.0, window, steps + 1)
    return PostLock(tau=tau, M_R=M_R, M_R_peak=float(np.max(np.abs(M_R))), window=window,
                    info={"omega_1": omega_1, "latch_energy_lost": lost})


@contextmanager
def captured_warnings():
    """MuJoCo's warning texts while the engine runs, instead of its default handler (which prints
    them and appends them to MUJOCO_LOG.TXT in the working folder); the counters in data.warning
    are what decides a failure."""
    import mujoco

    said: list[str] = []
    previous = mujoco.get_mju_user_warning()
    mujoco.set_mju_user_warning(said.append)
    try:
        yield said
    finally:
        mujoco.set_mju_user_warning(previous)
