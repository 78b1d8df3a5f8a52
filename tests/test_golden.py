"""What the CLI prints for the memo's cases and the cookbook, pinned to the byte while the code is
moved around it (the renovation, issue 23): each command's output is compared with the one recorded
before the move, in tests/golden/.  Only what names the code itself (the source hash in versions and
cache keys), the examples' folder and the wall-clock times are masked; every number stays as printed.

To record again after a change that is meant to change the numbers (say why in the commit):
    python tests/test_golden.py
"""
from __future__ import annotations

import contextlib
import io
import re
import sys
import tempfile
from pathlib import Path

import pytest

from boomdeploy.cli import main
from boomdeploy.provenance import source_hash

GOLDEN = Path(__file__).parent / "golden"
EXAMPLES = Path(__file__).parents[1] / "examples"

COMMANDS: dict[str, list[str]] = {
    # the memo's fixed-hub cases (m_T = 1) on every reduced level, as a table and as JSON
    **{f"run_{model}_k{k}": ["run", "--model", model, f"--k={k}", "--json"]
       for model in ("linear", "f1", "f2", "f3", "f4", "rigid", "ritz") for k in ("0.1", "1", "10")},
    **{f"table_{model}_k1": ["run", "--model", model, "--k=1"] for model in ("f4", "ritz", "rigid")},
    # a free hub with damping, and the post-lock-up solution with its root moment
    **{f"run_{model}_free": ["run", "--model", model, "--k=2", "--m-T=0.5", "--m-R=1", "--zeta=0.1", "--json"]
       for model in ("linear", "f4", "rigid", "ritz")},
    "post_f4_k1": ["run", "--model", "f4", "--k=1", "--post-lock", "2", "--json"],
    "post_f4_k10_table": ["run", "--model", "f4", "--k=10", "--m-T=2", "--post-lock", "1.5"],
    # the full models at fixed (cheap) settings
    "run_exudyn_k1": ["run", "--model", "exudyn:n_el=4:dtau=0.01", "--k=1", "--post-lock", "1", "--json"],
    "run_exudyn_free": ["run", "--model", "exudyn:n_el=3:dtau=0.01", "--k=3", "--m-R=2", "--zeta=0.05"],
    "run_mujoco_free": ["run", "--model", "mujoco:n=8:dt=0.001", "--k=1", "--m-R=2", "--json"],
    "compare_k1": ["compare", "--models", "f4,linear,f2,ritz,rigid", "--k=1", "--m-T=0.3"],
    "compare_k5_json": ["compare", "--models", "ritz:modes=4,f4,exudyn:n_el=3:dtau=0.01", "--k=5", "--json"],
    # the scenario cookbook
    **{f"simulate_{p.stem}": ["simulate", str(p), "--json"] for p in sorted(EXAMPLES.glob("*.toml"))},
    **{f"simulate_table_{stem}": ["simulate", str(EXAMPLES / f"{stem}.toml")]
       for stem in ("unequal_booms", "constant_torque", "spin_up")},
    # sweeps: what they print and the tables they write ({out}: a fresh folder), failures included
    "sweep_levels": ["sweep", "--models", "f1,f4,linear", "--logspace", "0.1", "30", "6", "--m-T=0.5",
                     "--out", "{out}/s.csv", "--cache", "{out}/cache", "-q"],
    "sweep_m_R": ["sweep", "--models", "f4", "--param", "m_R", "--values", "0.5,inf,2", "--k=3",
                  "--out", "{out}/m.csv", "--cache", "{out}/cache", "-q"],
}
_SLOW = {"simulate_four_booms", "compare_k5_json"}


def output(argv: list[str]) -> str:
    """What ``boomdeploy argv`` prints (stdout, then the exit status, then the .csv files it
    wrote into ``{out}``), the source hash masked."""
    out = io.StringIO()
    with tempfile.TemporaryDirectory() as tmp, contextlib.redirect_stdout(out):
        code = main([a.replace("{out}", tmp) for a in argv])
        print(f"exit {code}")
        for f in sorted(Path(tmp).glob("*.csv")):
            print(f"--- {f.name}\n{f.read_text()}", end="")
    text = out.getvalue().replace(source_hash(), "<source>").replace(tmp, "<out>")
    text = re.sub(re.escape(str(EXAMPLES)), "<examples>", text)
    return re.sub(r'("wall_time(_total)?_s": )[0-9.e+-]+', r"\1<seconds>", text)  # the clock, not the physics


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n in _SLOW else n
                                  for n in COMMANDS])
def test_output_is_what_was_recorded(name):
    recorded = (GOLDEN / f"{name}.txt").read_text()
    assert output(COMMANDS[name]) == recorded, f"boomdeploy {' '.join(COMMANDS[name])}"


if __name__ == "__main__":     # python tests/test_golden.py [NAME_PREFIX]
    GOLDEN.mkdir(exist_ok=True)
    for name, argv in COMMANDS.items():
        if len(sys.argv) > 1 and not name.startswith(sys.argv[1]):
            continue
        (GOLDEN / f"{name}.txt").write_text(output(argv))
        print(name, file=sys.stderr)
