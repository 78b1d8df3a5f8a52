"""Cost of certification on the reference table: a reduced level and MuJoCo, side by side.

    .venv/bin/python bench/bench_certify.py [--workers 2] [--out out/certify] [--level f4]

Targets (issue 12): certifying MuJoCo on the benchmark set <= 5 min on 2 cores; certifying a
reduced level <= 30 s.  Prints each wall time (convergence reruns included), its share of the
target, the seconds summed over the cases, the CPU seconds of this process and its workers
(resource.getrusage: on a machine shared with other jobs, CPU / workers is what the wall time
would be on idle cores), and writes both reports (the MuJoCo one is what
docs/mujoco.md quotes).  The reduced level's time includes numba's compilation when the cache is cold.
"""
from __future__ import annotations

import argparse
import os
import resource
import time

import matplotlib

matplotlib.use("Agg")        # a script: files only

from boomdeploy.compare import get_engine  # noqa: E402
from boomdeploy.compare.certify import certify  # noqa: E402
from boomdeploy.compare.certify_report import write_report  # noqa: E402

TARGETS = {"reduced": 30.0, "mujoco": 300.0}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--out", default="out/certify")
    ap.add_argument("--level", default="f4")
    args = ap.parse_args()
    def cpu() -> float:
        return sum(r.ru_utime + r.ru_stime for r in (resource.getrusage(resource.RUSAGE_SELF),
                                                      resource.getrusage(resource.RUSAGE_CHILDREN)))

    for label, word in (("reduced", args.level), ("mujoco", "mujoco")):
        t, c0 = time.perf_counter(), cpu()
        cert = certify(get_engine(word), workers=args.workers, progress=print)
        wall, used = time.perf_counter() - t, cpu() - c0
        report = write_report(cert, os.path.join(args.out, word), plots=True)
        summed = sum(c.seconds for c in cert.cases) + sum(c.seconds for c in cert.convergence)
        print(f"{word}: {len(cert.cases)} cases, {cert.outcome.value} "
              f"({len(cert.cases) - len(cert.failures)} pass); wall {wall:.1f} s on {args.workers} workers "
              f"= {wall / TARGETS[label]:.0%} of the {TARGETS[label]:g} s target; case seconds summed {summed:.1f} "
              f"(convergence reruns {sum(c.seconds for c in cert.convergence):.1f}); CPU {used:.1f} s, "
              f"/ {args.workers} = {used / args.workers:.1f} s = {used / args.workers / TARGETS[label]:.0%} of the "
              f"target; report {report}")


if __name__ == "__main__":
    main()
