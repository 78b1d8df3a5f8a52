"""docs/engines.md runs as written: its blocks in order, in an empty folder.

```python``` blocks whose first line is `# file: NAME` are written to NAME, ```python``` blocks are executed (one namespace
for the page), each line of a ```bash``` block (`boomdeploy ...`) runs through the CLI and must end
with the exit status its `# exit status N` comment states; the install block is not run.  (The
docs-wide runner, tests/test_docs.py, skips these blocks with that reason: it has no small
reference table and no files written from blocks.)  Certification reads one reference case here
(a damped non-fragile one of the project's table, or the tests' stand-in until it exists) and
skips the convergence rerun, so the page's commands cost seconds, not minutes."""
import re
import shlex
import sys
from pathlib import Path

import pytest

from boomdeploy.cli import main
from boomdeploy.compare import certify as C

pytest.importorskip("mujoco")
pytest.importorskip("pandas")

DOC = Path(__file__).resolve().parents[1] / "docs" / "engines.md"
BLOCK = re.compile(r"```(\w+)\n(?:# file: (\S+)\n)?(.*?)```", re.S)


def small_reference():
    from boomdeploy.compare.reference import load

    try:
        table = load()
    except FileNotFoundError:      # the table's data is not in this checkout yet
        sys.path.insert(0, str(Path(__file__).parent))
        from standin_reference import make

        from boomdeploy import Case

        return (make("free-damped", Case(1.0, m_R=2.0, zeta=0.05)),)
    # a damped, non-fragile case where the boom bends (|w_lock| > 0.01) at moderate k (MuJoCo's N = 20 is
    # converged there, docs/mujoco.md)
    return tuple(r for r in table if not r.fragile and r.case.zeta > 0 and abs(r.w_lock) > 0.01
                 and r.case.k <= 3 and r.post_lock_periods is not None)[:1]


@pytest.mark.slow
def test_the_tutorial_runs_as_written(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    reference = small_reference()
    monkeypatch.setattr(C, "load_reference", lambda: reference)
    monkeypatch.setattr(C, "CONVERGENCE_CASES", 0)       # the convergence rerun is tested in test_certify.py
    namespace = {"__name__": "engines_doc"}
    ran = {"python": 0, "cli": 0, "file": 0}
    try:
        for lang, name, code in BLOCK.findall(DOC.read_text()):
            if name:
                (tmp_path / name).write_text(code)
                ran["file"] += 1
            elif lang == "python":
                exec(compile(code, f"engines.md block {sum(ran.values())}", "exec"), namespace)
                ran["python"] += 1
            elif lang == "bash" and "pip install" not in code:
                for line in code.splitlines():
                    if not line.strip():
                        continue
                    expected = int(re.search(r"# exit status (\d+)", line).group(1))
                    argv = shlex.split(line, comments=True)
                    assert argv[0] == "boomdeploy"
                    assert main(argv[1:]) == expected, (line, capsys.readouterr())
                    ran["cli"] += 1
    finally:
        for mod in ("rigidboom", "test_my_engine"):
            sys.modules.pop(mod, None)
    assert ran == {"python": 4, "cli": 4, "file": 2}
    assert (tmp_path / "mujoco-report" / "report.html").exists()
    assert "rigidboom:deploy" in (tmp_path / "errors.csv").read_text()
