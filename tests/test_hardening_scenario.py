"""Hostile scenarios (issue 22): extreme but finite inputs, slow and runaway laws, Ctrl-C outside
the solve, laws failing without a location, TOML nested too deeply.  Each is run as a user runs
it: `boomdeploy simulate FILE` in a subprocess where exit codes, stderr or signals matter."""
from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import time
import warnings

import pytest

from boomdeploy import scenario as S
from boomdeploy.case import ParameterError

BASE = """name = "hostile"
[hub]
kind = "fixed"
[end]
time = {end}
[solver]
dt = 0.01
{solver}
[[boom]]
length = 1.0
EI = 1.0
mass_per_length = 1.0
n_el = 4
drive = {{ kind = "law", law = "{law}" }}
"""


def toml(law="0.1", end=0.5, solver="", **replace) -> str:
    text = BASE.format(law=law, end=end, solver=solver)
    for old, new in replace.items():
        old = old.replace("__", " = ")
        assert old in text, old
        text = text.replace(old, new)
    return text


def simulate(tmp_path, text, *args, timeout=60, name="s.toml"):
    """`boomdeploy simulate` of scenario text with every warning an error: (exit status, stderr lines)."""
    path = tmp_path / name
    path.write_text(text)
    p = subprocess.run([sys.executable, "-W", "error", "-m", "boomdeploy", "simulate", str(path), *args],
                       capture_output=True, text=True, timeout=timeout, cwd=tmp_path)
    return p.returncode, p.stderr.splitlines()


def refused(tmp_path, text, pattern, name="s.toml"):
    """Exit 2 with one line "boomdeploy: error: FILE: ..." matching ``pattern``."""
    import re

    code, err = simulate(tmp_path, text, name=name)
    assert code == 2 and len(err) == 1, (code, err)
    assert err[0].startswith(f"boomdeploy: error: {tmp_path / name}: "), err
    assert re.search(pattern, err[0]), err[0]


# --- 1. extreme but finite inputs, refused by name up front -------------------------------------

def boom(**kw):
    b = dict(length=1.0, EI=1.0, mass_per_length=1.0, n_el=4, drive=S.TorqueDrive(0.1))
    b.update(kw)
    return S.Boom(**b)


def scenario(hub=S.FixedHub(), end=S.End(0.5), solver=S.Solver(dt=0.01), **kw):
    return S.Scenario(hub=hub, booms=(boom(**kw),), end=end, solver=solver)


EXTREMES = [
    (lambda: scenario(EI=1e300), r"^boom\[0\]\.EI must be within 1e-38 \.\. 1e\+38"),
    (lambda: scenario(EI=1e-300), r"^boom\[0\]\.EI must be within"),
    (lambda: scenario(mass_per_length=1e-300), r"^boom\[0\]\.mass_per_length must be within"),
    (lambda: scenario(mass_per_length=1e39), r"^boom\[0\]\.mass_per_length must be within"),
    (lambda: scenario(length=1e-39), r"^boom\[0\]\.length must be within"),
    (lambda: scenario(EA=1e300), r"^boom\[0\]\.EA must be within"),
    (lambda: scenario(tip_mass=1e-300), r"^boom\[0\]\.tip_mass must be within"),
    (lambda: scenario(tip_inertia=1e300), r"^boom\[0\]\.tip_inertia must be within"),
    (lambda: scenario(root=(1e7, 0.0)), r"^boom\[0\]\.root must lie within 1e\+06 lengths"),
    (lambda: scenario(drive=S.TorqueDrive(1e300)), r"^boom\[0\]\.drive\.torque must be within"),
    (lambda: scenario(drive=S.TorqueDrive(-1e-300)), r"^boom\[0\]\.drive\.torque must be within"),
    (lambda: scenario(drive=S.SpringDrive(1e300)), r"^boom\[0\]\.drive\.stiffness must be within"),
    (lambda: scenario(drive=S.SpringDrive(1.0, damping=1e-300)), r"^boom\[0\]\.drive\.damping must be within"),
    (lambda: scenario(drive=S.SpringDrive(1.0, neutral=1e300)), r"^boom\[0\]\.drive\.neutral must be within"),
    (lambda: scenario(drive=S.LawDrive("0", damping=1e300)), r"^boom\[0\]\.drive\.damping must be within"),
    (lambda: scenario(drive=S.StopDrive(angle=1e20, stiffness=1.0)), r"^boom\[0\]\.drive\.angle must be within"),
    (lambda: scenario(drive=S.StopDrive(angle=1.0, stiffness=1e300)), r"^boom\[0\]\.drive\.stiffness must be"),
    (lambda: scenario(drive=S.StopDrive(angle=1.0, stiffness=1.0, width=1e-12)), r"^boom\[0\]\.drive\.width must be >= 1e-09"),
    (lambda: scenario(drive=(S.TorqueDrive(1.0), S.StopDrive(angle=1.0, stiffness=1.0, damping=1e40))),
     r"^boom\[0\]\.drive\[1\]\.damping must be within"),
    (lambda: scenario(latch=S.SpringLatch(1e300)), r"^boom\[0\]\.latch\.stiffness must be within"),
    (lambda: scenario(latch=S.SpringLatch(1.0, damping=1e300)), r"^boom\[0\]\.latch\.damping must be within"),
    (lambda: scenario(hub=S.FreeHub(1e-300, 1.0)), r"^hub\.mass must be within"),
    (lambda: scenario(hub=S.FreeHub(1.0, 1e300)), r"^hub\.inertia must be within"),
    (lambda: scenario(hub=S.GuidedHub(1e300)), r"^hub\.mass must be within"),
    (lambda: scenario(end=S.End(1e300)), r"^end\.time must be within"),
    (lambda: scenario(end=S.End(1.0, event="all-locked", after=1e-300)), r"^end\.after must be within"),
    (lambda: scenario(solver=S.Solver(dt=1e-300)), r"^solver\.dt must be within"),
    (lambda: scenario(solver=S.Solver(law_time_limit=1e300)), r"^solver\.law_time_limit must be <= 1e\+06"),
    (lambda: scenario(solver=S.Solver(law_time_limit=0.0)), r"^solver\.law_time_limit must be > 0"),
    (lambda: scenario(solver=S.Solver(law_time_limit="5")), r"^solver\.law_time_limit must be a number"),
    (lambda: S.Scenario(hub=S.FixedHub(), booms=(boom(),), end=S.End(0.5), scales=S.Scales(moment=1e300)),
     r"^scales\.moment must be within"),
]


@pytest.mark.parametrize("make, message", EXTREMES)
def test_extreme_parameters_are_refused_by_name(make, message):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ParameterError, match=message):
            make()


@pytest.mark.parametrize("replace, message", [
    ({"EI__1.0": "EI = 1e300"}, r"boom\[0\]\.EI must be within 1e-38 \.\. 1e\+38"),
    ({"mass_per_length__1.0": "mass_per_length = 1e-300"}, r"boom\[0\]\.mass_per_length must be within"),
    # in range each, too far apart together: named by the step and what makes the stiff mode
    ({"EI__1.0": "EI = 1e10"}, r"solver\.dt = 0\.01 is too long for boom\[0\]'s stiffest mode \(omega ~ \S+ from EA"),
    ({"mass_per_length__1.0": "mass_per_length = 1e-12"}, r"solver\.dt = 0\.01 is too long .* from EA, "
                                                           r"mass_per_length = 1e-12.*use solver\.dt <= "),
    ({"EI__1.0": "EI = 1e30\nEA = 1e38"}, r"solver\.dt = 0\.01 is too long .* from EA"),
    ({"length__1.0": "length = 1e-30"}, r"boom\[0\]\.EA = 1e\+65 \(default 100000 EI / length\^2"),
    ({'kind__"fixed"': 'kind = "free"\nmass = 1.0\ninertia = 1e-17'},
     r"hub\.inertia = 1e-17 is round-off next to the booms' inertia about the hub, ~1: it must be at least 2\.22e-13"),
    ({'kind__"fixed"': 'kind = "free"\nmass = 1e-38\ninertia = 1e-38'}, r"hub\.inertia = 1e-38 is round-off"),
])
@pytest.mark.slow
def test_extreme_inputs_from_the_cli_are_one_line_errors_without_warnings(tmp_path, replace, message):
    refused(tmp_path, toml(**replace), message)


def theta_end(sc):
    from boomdeploy.models.outputs import simulate_scenario

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return simulate_scenario(sc).series["theta[0]"][-1]


def test_a_stiff_boom_within_the_step_limit_moves_as_the_rigid_pendulum():
    """(omega_max dt)^2 = 1.5e9 (EI = 1e5, EA = 1e5 EI / L^2), just below STIFF_STEP_LIMIT: theta
    at t = 0.5 under the torque 0.1 is the rigid boom's, T t^2 / (2 m L^2 / 3)."""
    from boomdeploy.models.outputs import STIFF_STEP_LIMIT, stiffest_mode

    b = boom(EI=1e5)
    assert 1e9 < stiffest_mode(b)[0] * 0.01**2 < STIFF_STEP_LIMIT
    assert theta_end(scenario(EI=1e5)) == pytest.approx(0.1 * 0.5**2 / (2 / 3), rel=1e-3)


@pytest.mark.parametrize("unit", [1e-30, 1e-12, 1e12, 1e30])
def test_a_scenario_in_other_units_moves_the_same(unit):
    """EI, mass and torque all times ``unit`` (force and mass scales together, time unchanged):
    the same motion.  A fixed Newton tolerance of 1e-10 let the 1e-12 boom lock at t = 0.46."""
    reference = theta_end(scenario(drive=S.TorqueDrive(0.1)))
    theta = theta_end(scenario(EI=unit, mass_per_length=unit, drive=S.TorqueDrive(0.1 * unit)))
    assert theta == pytest.approx(reference, rel=1e-6)


def test_a_law_value_beyond_the_range_is_refused_by_name(tmp_path):
    refused(tmp_path, toml(law="1e300"), r"boom\[0\]\.drive\.law = '1e300' is 1e\+300, beyond \+-1e\+38, at t = 0$")
    refused(tmp_path, toml(**{'kind__"fixed"': 'kind = "prescribed"\nx = "1e300*t"'}),
            r"hub\.x = '1e300\*t' is 1e\+294, beyond \+-1e\+38, at t = 1e-06$")


# --- 2. Ctrl-C in the linearisation, the start accelerations and every law evaluation -----------

HARNESS = '''
import os, sys, time
from boomdeploy import scenario as S, cli

ORDER = ("histories", "check_verlet_step", "linearized", "_solve", "set_pendulum_start_acceleration", "start_pose", "__post_init__")


def phase():
    names, f = set(), sys._getframe(2)
    while f is not None:
        names.add(f.f_code.co_name)
        f = f.f_back
    return next((p for p in ORDER if p in names), "other")


def slow(t):
    """0, but where the run is in the phase PHASE: mark it in MARK, then sleep a minute."""
    if phase() == os.environ["PHASE"]:
        open(os.environ["MARK"], "a").close()
        time.sleep(60)
    return 0.0


S.NAMES["slow"] = slow
sys.exit(cli.main(sys.argv[1:]))
'''

# (phase, scenario): the law (or hub motion) calls slow(t), which sleeps in that phase only
PHASES = [
    ("linearized", toml(law="0.1 + slow(t)")),                                   # the first mass matrix
    ("set_pendulum_start_acceleration", toml(law="0.1 + slow(t)")),             # its U^T F in Python
    ("_solve", toml(law="0.1 + slow(t)")),                                       # Newton's law calls
    ("histories", toml(law="0.1 + slow(t)")),                                    # the outputs' mass matrix
    ("check_verlet_step", toml(law="0.1 + slow(t)", end=0.01, solver='method = "verlet"').replace(
        "dt = 0.01", "dt = 5e-5") + 'latch = { kind = "none" }\n'),                      # its stable step
    ("_solve", toml(**{'kind__"fixed"': 'kind = "prescribed"\nx = "slow(t)"'})),  # a hub motion
    ("__post_init__", toml(**{'kind__"fixed"': 'kind = "prescribed"\nx = "slow(t)"'})),  # read: x(0)
    ("start_pose", toml(**{'kind__"fixed"': 'kind = "prescribed"\nx = "slow(t)"'})),
]


def harness(tmp_path, phase, text):
    (tmp_path / "harness.py").write_text(HARNESS)
    (tmp_path / "s.toml").write_text(text)
    mark = tmp_path / "mark"
    env = dict(os.environ, PHASE=phase, MARK=str(mark))
    p = subprocess.Popen([sys.executable, "-W", "error", str(tmp_path / "harness.py"), "simulate", str(tmp_path / "s.toml")],
                         env=env, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return p, mark


def wait_for(p, mark, seconds=60):
    start = time.monotonic()
    while not mark.exists():
        assert p.poll() is None, p.communicate()
        assert time.monotonic() - start < seconds, "the phase never came"
        time.sleep(0.05)


@pytest.mark.parametrize("phase, text", PHASES, ids=[f"{p}-{i}" for i, (p, _) in enumerate(PHASES)])
@pytest.mark.slow
def test_ctrl_c_in_a_slow_law_ends_the_run_wherever_it_is(tmp_path, phase, text):
    """A real SIGINT while the law sleeps in that phase: exit 130 and the one line, within seconds
    (the law sleeps 60 s; the time limit, 5 s by default, is not what ends it), nothing left."""
    p, mark = harness(tmp_path, phase, text)
    try:
        wait_for(p, mark)
        time.sleep(0.2)
        p.send_signal(signal.SIGINT)
        sent = time.monotonic()
        out, err = p.communicate(timeout=30)
        assert time.monotonic() - sent < 4.0
    finally:
        if p.poll() is None:
            p.kill()
            p.communicate()
    assert (p.returncode, err) == (130, "boomdeploy: interrupted\n")


# --- 3. a law that runs away: float expressions and a time limit per evaluation -----------------

@pytest.mark.parametrize("phase, text", [(p, t.replace("[solver]\n", "[solver]\nlaw_time_limit = 0.5\n"))
                                         for p, t in PHASES[:-1]],
                         ids=[f"{p}-{i}" for i, (p, _) in enumerate(PHASES[:-1])])
@pytest.mark.slow
def test_a_law_past_its_time_limit_is_a_one_line_error_naming_it(tmp_path, phase, text):
    p, mark = harness(tmp_path, phase, text)
    try:
        out, err = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
            p.communicate()
    assert mark.exists() and p.returncode == 2, err
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"boomdeploy: error: {tmp_path / 's.toml'}: "), lines
    assert "took longer than solver.law_time_limit = 0.5 s (one evaluation) at t = " in lines[0]
    assert ("boom[0].drive.law = '" in lines[0]) != ("hub.x = 'slow(t)'" in lines[0])


def test_a_python_law_past_its_time_limit_from_the_api():
    from boomdeploy.models.outputs import simulate_scenario

    def stuck(theta, theta_dot, t):
        time.sleep(60)

    sc = scenario(drive=S.LawDrive(stuck), solver=S.Solver(dt=0.01, law_time_limit=0.2))
    start = time.monotonic()
    with pytest.raises(S.LawFailure, match=r"^boom\[0\]\.drive\.law = stuck took longer than "
                                           r"solver\.law_time_limit = 0\.2 s \(one evaluation\) at theta = 0, "
                                           r"theta_dot = 0, t = 0$"):
        simulate_scenario(sc)
    assert time.monotonic() - start < 20


def test_a_python_law_stuck_in_an_integer_power_is_stopped_too():
    """CPython's integer power checks for signals: 7**7**8 (2.2 s alone) ends at the limit."""
    from boomdeploy.models.outputs import simulate_scenario

    def power(theta, theta_dot, t):
        return float(7 ** 7 ** 8 % 3)

    sc = scenario(drive=S.LawDrive(power), solver=S.Solver(dt=0.01, law_time_limit=0.1))
    with pytest.raises(S.LawFailure, match=r"^boom\[0\]\.drive\.law = power took longer than solver\.law_time_limit = 0\.1 s"):
        simulate_scenario(sc)


def test_a_prescribed_hub_function_is_timed_when_the_scenario_is_made():
    with pytest.raises(S.LawFailure, match=r"^hub\.y = <lambda> took longer than solver\.law_time_limit = 0\.2 s"):
        S.Scenario(hub=S.PrescribedHub(y=lambda t: time.sleep(60)), booms=(boom(lock_angle=0.0, drive=S.NoDrive()),),
                   end=S.End(0.5), solver=S.Solver(law_time_limit=0.2))


@pytest.mark.parametrize("law", ["10**10**10", "2**2**2**2**2**2", "floor(1e300)**floor(1e300)",
                                 "((t==t)+(t==t))**((t==t)+(t==t))**((t==t)+(t==t)+(t==t))**100",
                                 "(-10)**10**10", "exp(10)**exp(10)", "floor(1e300)*floor(1e300)*floor(1e300)"])
def test_a_runaway_power_is_refused_at_once_as_not_finite(tmp_path, law):
    """Integer powers would run for hours inside one C call, and products of floor()s grow without
    end; in floating point they overflow."""
    start = time.monotonic()
    refused(tmp_path, toml(law=law), r"boom\[0\]\.drive\.law = '.*' is -?inf at t = 0$")
    assert time.monotonic() - start < 30


@pytest.mark.parametrize("law, message", [
    ("1" + "0" * 400, r"a number of 401 digits is beyond a float's range"),
    ("().__class__", r"Attribute is not allowed in an expression"),
    ("[0]*10", r"List is not allowed"),
    ("[t for t in (1,)]", r"ListComp is not allowed"),
    ("(t==t) << 10", r"LShift is not allowed"),
    ("'a'*3", r"'a' is not a real number"),
    ("1j", r"1j is not a real number"),
    ("sqrt(x=t)", r"only math's functions may be called"),
    ("lambda: 1", r"Lambda is not allowed"),
    ("-" * 100000 + "1", r"the expression is 100001 characters long, more than the 10000 a formula takes"),
    ("-" * 4000 + "1", r"the expression is nested too deeply \(4001 characters\)"),
    # a 3 MB balanced sum took 22 s to parse and check, in C code a Ctrl-C cannot interrupt
    ("+".join(["0*sin(theta)"] * 200000), r"the expression is 2599999 characters long"),
])
def test_what_an_expression_cannot_be_is_refused_when_read(tmp_path, law, message):
    refused(tmp_path, toml(law=law), r"boom\[0\]\.drive\.law: " + message)


# --- 4. a law's error says where it failed ----------------------------------------------------

@pytest.mark.parametrize("law, message", [
    ("10**10**3", r"law = '10\*\*10\*\*3' is inf at t = 0$"),
    ("sqrt(-1)", r"law = 'sqrt\(-1\)' failed at t = 0: ValueError: math domain error$"),
    ("sqrt(-1 - theta)", r"law = 'sqrt\(-1 - theta\)' failed at theta = 0: ValueError: math domain error \(at t = 0\)$"),
    ("1/(t - t)", r"law = '1/\(t - t\)' failed at t = 0: ZeroDivisionError: float division by zero$"),
    ("0*theta + log(0.2 - t)", r"law = '0\*theta \+ log\(0\.2 - t\)' failed at theta = \S+, t = 0\.2\d*: "
                                r"ValueError: math domain error$"),
    ("1e300*exp(t) - 1e300", r"is inf at t = 0\.\d+$|beyond \+-1e\+38, at t = 0\.\d+$"),
])
def test_a_failing_law_names_itself_its_boom_the_time_and_what_it_read(tmp_path, law, message):
    refused(tmp_path, toml(law=law), r"^boomdeploy: error: \S+: boom\[0\]\.drive\." + message)


def test_a_python_law_that_raises_or_returns_nan_names_where():
    from boomdeploy.models.outputs import simulate_scenario

    def bad(theta, theta_dot, t):
        raise RuntimeError("sensor offline")

    with pytest.raises(S.LawFailure, match=r"^boom\[0\]\.drive\.law = bad failed at theta = 0, theta_dot = 0, t = 0: "
                                           r"RuntimeError: sensor offline$"):
        simulate_scenario(scenario(drive=S.LawDrive(bad)))
    with pytest.raises(S.LawFailure, match=r"^boom\[0\]\.drive\[1\]\.law = <lambda> is nan at theta = \S+, theta_dot = \S+, "
                                           r"t = 0\.1\d*$"):
        simulate_scenario(scenario(drive=(S.TorqueDrive(0.1), S.LawDrive(lambda th, thd, t: math.nan if t > 0.1 else 0.0))))


# --- 5. malformed files -----------------------------------------------------------------------

@pytest.mark.parametrize("text", [
    "a = " + "[" * 10000 + "]" * 10000 + "\n" + toml(),
    "a = " + "{b = " * 10000 + "1" + "}" * 10000 + "\n" + toml(),
    toml(**{"EI__1.0": "EI = " + "[" * 900 + "1" + "]" * 900}),
    toml() + "\n[boom.latch]\nkind = " + "[" * 5000 + "]" * 5000 + "\n",
])
def test_toml_nested_too_deeply_is_exit_2_naming_the_file(tmp_path, text):
    refused(tmp_path, text, r"not a scenario file: its arrays or inline tables are nested too deeply")


@pytest.mark.parametrize("text, message", [
    ("\x00", r"not a TOML file"),
    ("[hub\n", r"not a TOML file"),
    (toml().replace("EI = 1.0", "EI = [1.0]"), r"boom\[0\]\.EI must be a number"),
    (toml().replace("law = \"0.1\"", "law = 0.1"), r"boom\[0\]\.drive\.law must be an expression string"),
    (toml(solver="law_time_limit = -1"), r"solver\.law_time_limit must be > 0"),
    (toml(**{"EI__1.0": "EI = 1" + "0" * 400}), r"boom\[0\]\.EI must be a number within a float's range, got an "
                                                r"integer of 401 digits$"),
    (toml(**{"n_el__4": "n_el = 1" + "0" * 400}), r"boom\[0\]\.n_el must be an integer >= 1 and <= 2147483647, got an "
                                                  r"integer of 401 digits$"),
])
def test_a_malformed_scenario_file_is_exit_2_naming_it(tmp_path, text, message):
    refused(tmp_path, text, message)


def test_a_file_without_end_is_refused_not_read(tmp_path):
    """/dev/zero was read until memory ran out; a FIFO waited for ever for a writer."""
    import os

    big = tmp_path / "big.toml"
    with open(big, "wb") as f:
        f.truncate(S.SCENARIO_FILE_LIMIT + 1)          # sparse: no disk used
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    for path, says in ((big, "longer than 16 MiB"), ("/dev/zero", "not a regular file"),
                       (fifo, "not a regular file"), (tmp_path, "not a regular file")):
        p = subprocess.run([sys.executable, "-m", "boomdeploy", "simulate", str(path)], capture_output=True,
                           text=True, timeout=60)
        assert (p.returncode, p.stderr) == (2, f"boomdeploy: error: {path}: not a scenario file: {says}"
                                               + ("" if says.startswith("longer") else
                                                  " (a FIFO, a device or a folder)") + "\n"), p.stderr


def test_the_law_time_limit_round_trips_through_toml():
    sc = scenario(solver=S.Solver(dt=0.01, law_time_limit=12.5))
    assert S.loads(S.dumps(sc)).solver.law_time_limit == 12.5
    assert S.loads(S.dumps(scenario())).solver.law_time_limit == S.LAW_TIME_LIMIT
