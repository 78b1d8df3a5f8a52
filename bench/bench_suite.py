"""The test suite's wall time against an earlier revision, side by side (issue 23: ``make test`` at
most 0.6x that of 4730e32).

Each revision is checked out in a temporary worktree with its own venv (the libraries shared with
this checkout's .venv, the package installed from that worktree), and its own ``make test`` command
(read from that revision's Makefile) is run; the two revisions take turns, A B A B ..., so that a
drift of the shared machine's speed falls on both.  Prints each run's wall time, the ratio pair by
pair and the median ratio.

    python bench/bench_suite.py                  # HEAD against 4730e32, one pair
    python bench/bench_suite.py --against REV --runs 3 --fast
"""
from __future__ import annotations

import argparse
import os
import re
import shlex
import statistics
import subprocess
import sys
import sysconfig
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_command(worktree: Path, target: str) -> list[str]:
    """The recipe of ``target`` in the revision's Makefile, with $(BIN) made the worktree's venv."""
    text = (worktree / "Makefile").read_text()
    recipe = re.search(rf"^{re.escape(target)}:[^\n]*\n\t([^\n]+)", text, re.M)
    if recipe is None:
        raise SystemExit(f"no '{target}' target in the Makefile of {worktree.name}")
    return shlex.split(recipe.group(1).replace("$(BIN)", str(worktree / ".venv" / "bin")))


def prepare(rev: str, where: Path) -> Path:
    """A worktree of ``rev`` with a venv that shares this checkout's libraries."""
    tree = where / rev
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q", str(tree), rev], check=True)
    subprocess.run([sys.executable, "-m", "venv", str(tree / ".venv")], check=True)
    site = Path(sysconfig.get_path("purelib"))          # this interpreter's (run it with .venv/bin/python)
    purelib = next((tree / ".venv" / "lib").glob("python*/site-packages"))
    (purelib / "shared.pth").write_text(f"{site}\n")
    subprocess.run([str(tree / ".venv/bin/python"), "-m", "pip", "install", "-q", "--no-deps", "-e", str(tree)],
                   check=True)
    return tree


def timed(command: list[str], cwd: Path) -> tuple[float, int]:
    # the notebook templates are in this venv's share/ (a worktree's venv has only the .pth)
    env = dict(os.environ, JUPYTER_PATH=str(Path(sys.prefix) / "share" / "jupyter"))
    start = time.perf_counter()
    done = subprocess.run(command, cwd=cwd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                          stdin=subprocess.DEVNULL)
    return time.perf_counter() - start, done.returncode


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--against", default="4730e32", help="the earlier revision (default 4730e32)")
    p.add_argument("--rev", default="HEAD", help="the revision measured (default HEAD)")
    p.add_argument("--runs", type=int, default=1, help="pairs of runs (default 1)")
    p.add_argument("--fast", action="store_true", help="this revision's 'make test-fast' instead of 'make test'")
    args = p.parse_args(argv)
    try:
        with tempfile.TemporaryDirectory(prefix="bench-suite-") as tmp:
            new, old = prepare(args.rev, Path(tmp)), prepare(args.against, Path(tmp))
            commands = {new: test_command(new, "test-fast" if args.fast else "test"), old: test_command(old, "test")}
            ratios = []
            for i in range(args.runs):
                (t_new, rc_new), (t_old, rc_old) = timed(commands[new], new), timed(commands[old], old)
                ratios.append(t_new / t_old)
                print(f"pair {i + 1}: {args.rev} {t_new:7.1f} s (exit {rc_new}), {args.against} {t_old:7.1f} s "
                      f"(exit {rc_old}), ratio {ratios[-1]:.3f}", flush=True)
            print(f"median ratio {args.rev} / {args.against}: {statistics.median(ratios):.3f} over {args.runs} pair(s)")
    finally:        # the worktrees' folders are gone with tmp: forget them too, however far it got
        subprocess.run(["git", "-C", str(ROOT), "worktree", "prune"], check=False)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
