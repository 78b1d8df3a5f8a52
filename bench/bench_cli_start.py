"""Start time of the command line: `boomdeploy --help` and argument errors against a bare
`python -c pass`, measured interleaved (the machine is shared and noisy), min and median.

Commands timed, each a new interpreter (the venv's python):
    bare            python -c pass
    --help          python -m boomdeploy --help
    argparse error  python -m boomdeploy run --model bogus --k 1
    value error     python -m boomdeploy run --k -1
    run f4          python -m boomdeploy run --model f4 --k 1   (a real solve, for scale)

Target (issue 15): --help and argument errors <= 0.15 s.

Run: .venv/bin/python bench/bench_cli_start.py [--repeats N]
"""
from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time

COMMANDS = {
    "bare": ["-c", "pass"],
    "--help": ["-m", "boomdeploy", "--help"],
    "argparse error": ["-m", "boomdeploy", "run", "--model", "bogus", "--k", "1"],
    "value error": ["-m", "boomdeploy", "run", "--k", "-1"],
    "run f4": ["-m", "boomdeploy", "run", "--model", "f4", "--k", "1"],
}


def wall(args) -> float:
    t = time.perf_counter()
    subprocess.run([sys.executable, *args], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    return time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=15)
    n = ap.parse_args().repeats
    for args in COMMANDS.values():        # warm the OS file cache and numba's cache once
        wall(args)
    times = {name: [] for name in COMMANDS}
    for _ in range(n):                    # interleaved: each round sees the same load
        for name, args in COMMANDS.items():
            times[name].append(wall(args))
    base = statistics.median(times["bare"])
    print(f"{'command':<16} {'min s':>7} {'median s':>9} {'median - bare s':>16} {'median / bare':>14}"
          f"   ({n} runs each)")
    for name, ts in times.items():
        med = statistics.median(ts)
        print(f"{name:<16} {min(ts):7.3f} {med:9.3f} {med - base:16.3f} {med / base:14.1f}")


if __name__ == "__main__":
    main()
