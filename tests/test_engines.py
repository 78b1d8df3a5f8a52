"""The engines' registry and word grammar (boomdeploy/words.py, compare/engines/): every built-in
engine is one entry whose options are exactly the ones its word takes, with their types and
defaults; a word reads back as itself; an engine added by one entry runs through get_engine,
safe_run, the schema check and the cost guard; the engine modules import no private names of
each other and form no cycle."""
from __future__ import annotations

import dataclasses
import importlib
import math
import re

import numpy as np
import pytest

from boomdeploy import Case, Deployment, Histories, ParameterError, Status, words
from boomdeploy.compare.engines import check_points, engine_key, get_engine, safe_run
from boomdeploy.compare.schema import violations
from boomdeploy.cost import Cost
from boomdeploy.reduced.levels import NAMES, REGISTRY
from boomdeploy.words import BuiltIn, EngineWord, Kind, Option, option_value, parse_word

# a value of its type for every option a built-in word takes: a new option needs one here
SAMPLE = {"modes": 3, "n_el": 4, "dtau": 0.01, "full": True, "estimate": False, "tau_max": 5.0, "tol_tau_D": 0.01,
          "tol_w_lock": 0.01, "n": 8, "dt": 1e-4, "dtau_out": 1e-3, "wall_limit": 100.0}
WRONG = {int: "2.5", float: "fast", bool: "1"}


def factory(entry: BuiltIn):
    module, attr = entry.factory.split(":")
    return getattr(importlib.import_module(module), attr)


def test_the_registry_lists_every_built_in_engine():
    assert words.builtin_names() == NAMES + ("exudyn", "mujoco")
    for level in REGISTRY:
        entry = words.builtin(level.name)
        assert entry.fixed == (("level", level.name),) and [o.name for o in entry.options] == list(level.options)
    for entry in words.builtins():
        assert entry.doc and entry.cost and all(isinstance(o, Option) and o.doc for o in entry.options)
    with pytest.raises(ParameterError, match="no built-in engine 'f9'; known: linear"):
        words.builtin("f9")


@pytest.mark.parametrize("entry", words.builtins(), ids=lambda e: e.name)
def test_each_entrys_options_are_the_ones_its_word_takes(entry):
    """Names, types and defaults of the entry are the engine's fields; each option given in the
    word reaches the engine; a wrong type and an unknown option are refused naming word and option
    (the fields a word does not set among them: post_lock_periods and tau_max of a level are the
    CLI's flags, refinement is refined()'s)."""
    if entry.name == "mujoco":
        pytest.importorskip("mujoco")
    fields = {f.name: f for f in dataclasses.fields(factory(entry))}
    assert {o.name for o in entry.options} <= set(fields)
    for option in entry.options:
        field = fields[option.name]
        assert field.default == option.default and option.type.__name__ in field.type, option
        word = f"{entry.name}:{option.name}={words.format_value(SAMPLE[option.name])}"
        assert getattr(get_engine(word), option.name) == SAMPLE[option.name], word
        wrong = f"{entry.name}:{option.name}={WRONG[option.type]}"
        with pytest.raises(ParameterError, match=rf"engine '{wrong}': option {option.name}=.* must be"):
            get_engine(wrong)
    for unknown in ("bogus", *sorted(set(fields) - {o.name for o in entry.options})):
        word = f"{entry.name}:{unknown}=1"
        with pytest.raises(ParameterError, match=re.escape(f"engine '{word}': unknown option(s) ['{unknown}']")):
            words.check_word(word)                  # the CLI's early check, before numpy loads
    assert get_engine(entry.name).name == entry.name


@pytest.mark.parametrize("text,kind,name,options", [
    ("f4", Kind.BUILTIN, "f4", ()),
    ("ritz:modes=8", Kind.BUILTIN, "ritz", (("modes", 8),)),
    ("exudyn:n_el=32:dtau=5e-4:estimate=false", Kind.BUILTIN, "exudyn",
     (("n_el", 32), ("dtau", 5e-4), ("estimate", False))),
    (" exudyn : n_el = 4 ", Kind.BUILTIN, "exudyn", (("n_el", 4),)),
    ("mujoco:n=20:dt=1e-4", Kind.BUILTIN, "mujoco", (("n", 20), ("dt", 1e-4))),
    ("mycode", Kind.PLUGIN, "mycode", ()),
    ("mycode:gain=2.5", Kind.PLUGIN, "mycode", (("gain", 2.5),)),
    ("pkg.mod:fn", Kind.IMPORT, "pkg.mod:fn", ()),
    ("pkg.mod:Cls.ENGINE:solver=RK45:exact=true:expr=a=b", Kind.IMPORT, "pkg.mod:Cls.ENGINE",
     (("solver", "RK45"), ("exact", True), ("expr", "a=b"))),
])
def test_the_word_grammar_round_trips(text, kind, name, options):
    word = parse_word(text)
    assert (word.kind, word.name, word.options, word.said) == (kind, name, options, text.strip())
    assert parse_word(str(word)) == word and parse_word(str(word)).said == str(word)


def test_one_value_rule():
    assert [option_value(t) for t in ("3", "-2", "3.0", "1e-3", "inf", "true", "false", "True", "RK45", "")] == [
        3, -2, 3.0, 1e-3, math.inf, True, False, "True", "RK45", ""]
    assert all(type(option_value(words.format_value(v))) is type(v) and option_value(words.format_value(v)) == v
               for v in (3, 2.0, 1e16, 5e-4, 0.1 + 0.2, True, False, "RK45"))
    for bad, says in (("f4:", "an empty engine option in 'f4:'"),
                      ("ritz:modes=3:modes=4", "'modes' given more than once"),
                      ("exudyn:=3", "must be name=value, got '=3'")):
        with pytest.raises(ParameterError, match=says):
            parse_word(bad)


# ------------------------------------------------------------------ an engine added by one entry
@dataclasses.dataclass(frozen=True)
class Toy:
    """The rigid boom on a fixed hub without damping in closed form, theta = (pi/2)(1 - cos(omega tau))
    (eq 7 with m_R = inf, zeta = 0 at omega = 1); ``broken``: its theta of the wrong sign."""

    omega: float = 1.0
    broken: bool = False
    post_lock_periods: float | None = None
    name = "toy"

    @property
    def key(self) -> str:
        return engine_key(self.name, {"omega": self.omega, "broken": self.broken}, "1")

    def cost(self, case: Case) -> Cost:
        return Cost.of_steps(200, 1e-6, "toy: 200 samples")

    def __call__(self, case: Case) -> Deployment:
        tau_D = math.pi / (2 * self.omega)
        tau = np.linspace(0.0, tau_D, 200)
        theta = (math.pi / 2) * (1 - np.cos(self.omega * tau)) * (-1 if self.broken else 1)
        z = np.zeros_like(tau)
        return Deployment(case, self.name, Status.LOCKED, "closed form", tau_D=tau_D, w_lock=0.0,
                          theta_dot_lock=self.omega * math.pi / 2, v_lock=0.0, histories=Histories(tau, theta, z, z))


TOY = BuiltIn("toy", f"{__name__}:Toy", (Option("omega", float, 1.0, "the pendulum's frequency over omega_p"),
                                         Option("broken", bool, False, "theta of the wrong sign")),
              "a closed-form rigid boom", "microseconds: 200 samples")


def test_an_engine_added_by_one_registry_entry_runs_everywhere_a_word_does(monkeypatch):
    with pytest.raises(ParameterError, match="unknown model 'toy'"):
        words.check_word("toy")
    monkeypatch.setattr(words, "ENGINES", words.ENGINES + (TOY,))
    assert words.check_word("toy:omega=2") == "toy:omega=2" and "toy" in words.builtin_names()
    case = Case(0.3)
    engine = get_engine("toy", post_lock_periods=None)
    result = safe_run(engine, case)
    assert result.status is Status.LOCKED and violations(result, case) == ()
    rigid = safe_run(get_engine("rigid"), case)                    # the reduced level's eq 7 agrees
    assert result.tau_D == pytest.approx(rigid.tau_D, abs=1e-9) == math.pi / 2
    assert get_engine("toy:omega=2")(case).tau_D == pytest.approx(math.pi / 4)
    assert 0 < check_points([(engine, case)], command="test") < 1
    broken = safe_run(get_engine("toy:broken=true"), case)
    assert broken.status is Status.FAILED and "engine 'toy' broke the result schema" in broken.reason
    for word, says in (("toy:omega=fast", "option omega='fast' must be a number (toy's omega is float)"),
                       ("toy:speed=2", "unknown option(s) ['speed']; toy takes the option(s) omega, broken")):
        with pytest.raises(ParameterError, match=re.escape(f"engine '{word}': {says}")):
            get_engine(word)


def test_an_engine_word_in_code_is_a_word_typed():
    word = EngineWord("ritz", Kind.BUILTIN, (("modes", 4),))
    assert get_engine(word).key == get_engine("ritz:modes=4").key and word.said == "ritz:modes=4"


def test_the_old_homes_still_import():
    """The names that moved into compare/engines/ stay importable from where they were (deprecated
    aliases, issue 23)."""
    from boomdeploy.compare import engines, plugins

    pytest.importorskip("mujoco")
    from boomdeploy.compare import mujoco_engine

    assert mujoco_engine.MujocoEngine is engines.MujocoEngine and mujoco_engine.Chain.build and mujoco_engine.MAX_HINGES
    assert plugins.Adapter is engines.Adapter and plugins.describe is engines.describe
    assert plugins.is_import_word("pkg.mod:fn") and plugins.GROUP == words.GROUP
    assert engines.MujocoEngine.from_options(n=4) == get_engine("mujoco:n=4")
    for name in ("check_points", "point_costs", "ExudynEngine", "ReducedEngine", "Adapter", "MujocoEngine",
                 "get_engine", "safe_run", "engine_key", "build_version", "option_value", "EngineWord"):
        assert getattr(engines, name) is not None


def test_every_engine_word_the_docs_and_the_cli_help_show_takes_those_options():
    """Each option in a built-in word shown in README.md, docs/*.md and the core with the CLI's help
    (``exudyn[:n_el=N:dtau=D]``, ``mujoco:n=20``, ...) is an option of that engine's entry."""
    from conftest import ROOT

    names = "|".join(re.escape(n) for n in sorted(words.builtin_names(), key=len, reverse=True))
    shown = re.compile(rf"(?<![\w.-])({names})((?:\[?:[A-Za-z_]+=[^]:`\"', )]*)+)")
    texts = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")), *sorted((ROOT / "boomdeploy").rglob("*.py"))]
    found = {}
    for path in texts:
        for name, tail in shown.findall(path.read_text()):
            found.setdefault(name, set()).update(re.findall(r":([A-Za-z_]+)=", tail))
    assert {"ritz", "exudyn", "mujoco"} <= set(found)
    for name, options in found.items():
        assert options <= {o.name for o in words.builtin(name).options}, (name, options)


def test_only_an_engine_with_a_guard_of_its_own_is_told_to_run_expensive():
    """--allow-expensive reaches the full model's guard inside its run whichever word made it; an
    engine without one (the reduced levels, MuJoCo: check_points is their guard) is left as it is."""
    from boomdeploy.compare.engines import allowing_expensive

    for word in ("exudyn", "exudyn:n_el=10000:dtau=1e-3"):
        engine = get_engine(word)
        assert not engine.allow_expensive and allowing_expensive(engine).allow_expensive
        assert allowing_expensive(engine).key == engine.key            # the same results: the same key
    for word in ("f4", "ritz:modes=4", "mujoco:n=8"):
        engine = get_engine(word)
        assert allowing_expensive(engine) is engine
