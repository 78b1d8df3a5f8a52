"""Plug-ins: module:callable words, the boomdeploy.engines entry-point group, options in the cache
key by themselves, post_lock_periods reaching every engine, engine versions in the tables."""
import csv
import json
import re
from importlib import metadata

import pytest

from boomdeploy import Case, ParameterError, Status, words
from boomdeploy.cli import main
from boomdeploy.compare import Adapter, get_engine
from boomdeploy.compare.engines import as_engine, engine_version

MODULE = '''
"""A third-party engine: the exact undamped rigid pendulum, theta = (pi/2)(1 - cos(omega tau))."""
import math

import numpy as np

from dataclasses import dataclass

from boomdeploy import Deployment, Histories, PostLock, Status

__version__ = "2.5"


def deploy(case, omega=1.0, post_lock_periods=None):
    tau_D = math.pi / (2 * omega)
    tau = np.linspace(0, tau_D, 200)
    z = np.zeros_like(tau)
    pl = None
    if post_lock_periods is not None:
        t = np.linspace(tau_D, tau_D + 2 * math.pi * post_lock_periods, 50)
        pl = PostLock(tau=t, M_R=np.ones_like(t), M_R_peak=1.0, window=2 * math.pi * post_lock_periods)
    return Deployment(case, "pendulum", Status.LOCKED, "closed form", tau_D=tau_D, w_lock=0.0,
                      theta_dot_lock=omega * math.pi / 2, v_lock=0.0, post_lock=pl,
                      histories=Histories(tau, (math.pi / 2) * (1 - np.cos(omega * tau)), z, z))


def no_post_lock(case):
    return deploy(case)


def typed(case, steps: int = 10, exact: bool = True, method="closed form", post_lock_periods=None):
    return deploy(case)


def quits(case, post_lock_periods=None):
    import sys

    sys.exit(3)


class Pendulum:
    name, key = "pendulum", "pendulum"

    def __call__(self, case):
        return deploy(case)


@dataclass(frozen=True)
class Stepped:
    """An engine object with an option field and a refined() that is broken."""
    dt: float = 0.01
    post_lock_periods: float | None = None
    name = "stepped"

    @property
    def key(self):
        return f"stepped:dt={self.dt}"

    def refined(self):
        raise RuntimeError("no finer step")

    def __call__(self, case):
        return deploy(case, post_lock_periods=self.post_lock_periods)


STEPPED = Stepped()
'''


@pytest.fixture
def third_party(tmp_path, monkeypatch):
    """An empty folder with one module in it, as a new user has: the working directory."""
    (tmp_path / "pendmod.py").write_text(MODULE)
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    yield tmp_path


def test_module_callable_words_with_options_and_post_lock(third_party):
    e = get_engine("pendmod:deploy:omega=2", post_lock_periods=1.5)
    assert e.name == "pendmod:deploy" and e.options == {"omega": 2} and e.version.startswith("2.5+src")
    r = e(Case(0.1))
    assert r.tau_D == pytest.approx(3.141592653589793 / 4) and r.post_lock.window == pytest.approx(3 * 3.14159, 1e-4)
    key = json.loads(e.key)
    assert key["options"] == {"omega": 2, "post_lock_periods": 1.5} and key["engine"] == "pendmod:deploy"
    assert get_engine("pendmod:deploy:omega=3").key != get_engine("pendmod:deploy:omega=2").key


def test_plug_in_mistakes_are_named_before_anything_runs(third_party):
    for word, name in (("pendmod:nothing", "no 'nothing'"), ("nomodule:deploy", "cannot import module 'nomodule'"),
                       ("pendmod:deploy:speed=2", "speed"), ("pendmod:deploy:omega", "name=value"),
                       ("unknownname", "unknown model 'unknownname'")):
        with pytest.raises(ParameterError, match=name):
            get_engine(word)
    with pytest.raises(ParameterError, match="post_lock_periods"):
        get_engine("pendmod:no_post_lock", post_lock_periods=1)


def test_option_values_are_checked_against_the_functions_parameters(third_party, capsys):
    """A word's option reaches a function as text where it is not a number: one whose parameter is
    annotated or defaulted as a number or a boolean must be one (exit 2 from the CLI, naming it);
    a text parameter takes text."""
    for word, said in (("pendmod:deploy:omega=abc", "omega='abc' must be a number (its default is 1.0)"),
                       ("pendmod:typed:steps=2.5", "steps=2.5 must be a whole number (annotated int)"),
                       ("pendmod:typed:exact=3", "exact=3 must be true or false (annotated bool)")):
        with pytest.raises(ParameterError, match=re.escape(said)):
            get_engine(word)
        assert main(["run", "--model", word, "--k", "1"]) == 2 and said in capsys.readouterr().err
    assert get_engine("pendmod:typed:steps=4:exact=false:method=RK45").options == {
        "steps": 4, "exact": False, "method": "RK45"}
    with pytest.raises(ParameterError, match="is the class Pendulum: name an instance"):
        get_engine("pendmod:Pendulum")


def test_engine_objects_are_held_to_the_rules_of_functions(third_party, tmp_path, capsys):
    """An engine object's options are type-checked like a function's; name and post_lock_periods
    are no options; it gets its module's version (so an edit of its file is not served from the
    cache); a refined() that raises is a line in the report, not the end of it; compare names two
    runs of one engine by the words typed."""
    with pytest.raises(ParameterError, match=re.escape("option dt='abc' must be a number (annotated float)")):
        get_engine("pendmod:STEPPED:dt=abc")
    for word in ("pendmod:STEPPED:name=x", "pendmod:deploy:post_lock_periods=2"):
        with pytest.raises(ParameterError, match="is not an engine option"):
            get_engine(word)
    version = engine_version(get_engine("pendmod:STEPPED:dt=0.02"))
    assert version.startswith("2.5+src")            # the module's __version__ and a hash of its source
    out = tmp_path / "rep"
    assert main(["certify", "pendmod:STEPPED:dt=0.02", "--cases", "fixed-mT1-k0.1-z0.02", "--workers", "1",
                 "--out", str(out), "-q", "--no-plots"]) == 5
    assert "Not run: the engine's refined() raised RuntimeError: no finer step." in (out / "report.md").read_text()
    assert main(["compare", "--k", "1", "--models", "pendmod:deploy,pendmod:deploy:omega=2"]) == 0
    assert "| pendmod:deploy:omega=2 | pendmod:deploy |" in capsys.readouterr().out


def test_an_engine_that_exits_is_a_failed_point_not_the_end(third_party, capsys):
    """sys.exit() inside an engine is its failure (exit status of the verdict, the reason shown),
    not a silent end of the command with the engine's code."""
    assert main(["compare", "--k", "1", "--models", "rigid,pendmod:quits"]) == 0
    assert "pendmod:quits: failed: engine 'pendmod:quits' raised SystemExit: 3" in capsys.readouterr().out


def test_the_cli_runs_a_plug_in_from_the_working_folder(third_party, capsys):
    assert main(["run", "--model", "pendmod:deploy:omega=1", "--k", "0.1", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "locked" and out["engine"]["version"].startswith("2.5")
    assert main(["compare", "--k", "0.1", "--models", "rigid,pendmod:deploy", "--out", "t.csv"]) == 0
    text = (third_party / "t.csv").read_text()
    assert "pendmod:deploy" in text and '"version": "2.5+src' in text        # engine and version in the table
    rows = list(csv.DictReader(line for line in text.splitlines() if not line.startswith("#")))
    assert rows[0]["model"] == "pendmod:deploy" and abs(float(rows[0]["d_tau_D"])) < 1e-9   # exact vs rigid


def test_entry_point_group(monkeypatch, third_party):
    ep = metadata.EntryPoint(name="pend", value="pendmod:deploy", group=words.GROUP)
    monkeypatch.setattr(words.metadata, "entry_points", lambda group: [ep] if group == words.GROUP else [])
    e = get_engine("pend:omega=1", post_lock_periods=2)
    assert e.name == "pend" and e(Case(0.1)).status is Status.LOCKED
    assert get_engine("f4").name == "f4"                  # built-in names win
    shadow = metadata.EntryPoint(name="rigid", value="pendmod:deploy", group=words.GROUP)
    monkeypatch.setattr(words.metadata, "entry_points", lambda group: [ep, shadow] if group == words.GROUP else [])
    with pytest.warns(UserWarning, match="plug-in 'rigid' .* is shadowed by the built-in"):
        eps = words.entry_points()
    assert set(eps) == {"pend"}


def test_adapter_from_function_and_engine_objects(third_party):
    import pendmod

    a = Adapter.from_function(pendmod.deploy, omega=2.0)
    assert a.name == "pendmod:deploy" and a(Case(0.1)).tau_D == pytest.approx(3.141592653589793 / 4)
    with pytest.raises(ParameterError, match="does not take"):
        Adapter.from_function(pendmod.deploy, gamma=1)
    mj = as_engine(get_engine("rigid"), post_lock_periods=1.0)
    assert mj.post_lock_periods == 1.0
    with pytest.raises(ParameterError, match="no option"):
        as_engine(get_engine("rigid"), n_el=3)


def test_sweep_rows_carry_the_engine_version(third_party):
    from boomdeploy.compare import sweep

    res = sweep([get_engine("pendmod:deploy")], [Case(0.1)], workers=1, progress=False)
    assert res.rows[0]["engine_version"].startswith("2.5+src")
    frame = res.to_frame()
    assert list(frame["model"]) == ["pendmod:deploy"] and frame["tau_D"].iloc[0] == pytest.approx(1.5707963)
