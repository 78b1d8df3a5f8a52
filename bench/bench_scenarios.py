"""Wall time of scenarios on the Exudyn model (issue 13's numbers).

    python bench/bench_scenarios.py                  # both tables, against the branch main
    python bench/bench_scenarios.py --against REV --repeats 5

1. A four-boom free-hub scenario, n_el 16 per boom, to tau = 10 (target <= 3 s on one core):
   the staged run alone and with every output.
2. The memo's case through this code (the scenario path) and through the code at git revision
   REV, side by side: each tree is exported (git archive) into a temporary folder, laid out as
   the installed package, and timed in its own subprocess, alternating, so both see the same
   machine load.  Target: the scenario path no more than 10 % slower.
3. Table 1's scenario with every output, this tree against REV the same way (the machine is
   shared: the ratio is the figure to read, not the seconds).
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LAYOUT = {"boomdeploy": "boomdeploy", "reduced": "boomdeploy/reduced", "models": "boomdeploy/models",
          "compare": "boomdeploy/compare"}
MEMO = ("import time, warnings; warnings.simplefilter('ignore');"
        "from boomdeploy import Case; from boomdeploy.models import deploy;"
        "deploy(Case(k=1.0, zeta=0.02), n_el=4, dtau=1e-2, estimate=False);"   # imports, JIT, caches
        "t0 = time.perf_counter();"
        "d = deploy(Case(k=1.0, m_R=2.0, zeta=0.02), n_el=16, dtau=1e-3, estimate=False, full=True);"
        "print(time.perf_counter() - t0, repr(d.tau_D))")
FOUR = ("import sys, time, warnings; warnings.simplefilter('ignore'); sys.path.insert(0, %r);"
        "from bench_scenarios import four_booms; from boomdeploy.models.outputs import simulate_scenario;"
        "t0 = time.perf_counter(); r = simulate_scenario(four_booms());"
        "print(time.perf_counter() - t0, repr(r.lockups[-1].time))") % str(Path(__file__).resolve().parent)


def four_booms():
    from boomdeploy import scenario as S

    return S.read(Path(__file__).resolve().parents[1] / "examples" / "four_booms.toml")


def table1(repeats):
    from boomdeploy.models import assembly, run
    from boomdeploy.models.outputs import simulate_scenario

    sc = four_booms()
    stages, full = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        r = run.run_stages(assembly.assemble(sc))
        stages.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        simulate_scenario(sc)
        full.append(time.perf_counter() - t0)
    print("1. four booms on a free hub, n_el 16 each, dt 1e-3, to t = 10 (target <= 3 s)")
    print(f"   lock-ups at {', '.join(f'{x.time:.4f} (boom {x.boom})' for x in r.lockups)}")
    print(f"   staged run: {statistics.median(stages):.2f} s, with every output: {statistics.median(full):.2f} s "
          f"(medians of {repeats})")


def export(rev: str, into: Path) -> Path:
    """The package of git revision ``rev`` laid out for import from ``into``."""
    raw = into / "raw"
    raw.mkdir(parents=True)
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev], check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(raw)], input=archive, check=True)
    site = into / "site"
    for src, dst in LAYOUT.items():
        (site / dst).parent.mkdir(parents=True, exist_ok=True)
        os.rename(raw / src, site / dst)
    return site


def side_by_side(rev, repeats, code, title):
    with tempfile.TemporaryDirectory() as tmp:
        trees = {"this tree (HEAD)": export("HEAD", Path(tmp) / "a"), f"{rev}": export(rev, Path(tmp) / "b")}
        times = {name: [] for name in trees}
        answers = {}
        for _ in range(repeats):
            for name, site in trees.items():
                env = {**os.environ, "PYTHONPATH": str(site), "PYTHONDONTWRITEBYTECODE": "1"}
                out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                                     check=True, cwd=tmp).stdout.split()
                times[name].append(float(out[0]))
                answers[name] = out[1]
    print(f"{title}, medians of {repeats}, alternating")
    med = {name: statistics.median(t) for name, t in times.items()}
    for name in trees:
        print(f"   {name:<22} {med[name]:.3f} s   last lock-up = {answers[name]}")
    a, b = med.values()
    print(f"   ratio this / {rev}: {a / b:.3f}")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--against", default="main", help="git revision to compare the memo's case with")
    p.add_argument("--repeats", type=int, default=3)
    args = p.parse_args()
    warnings.simplefilter("ignore", DeprecationWarning)
    table1(args.repeats)
    side_by_side(args.against, args.repeats, MEMO,
                 "2. the memo's full model (k = 1, m_R = 2, zeta = 0.02, n_el 16, dtau 1e-3, to lock-up)")
    side_by_side(args.against, args.repeats, FOUR, "3. table 1's scenario with every output")


if __name__ == "__main__":
    main()
