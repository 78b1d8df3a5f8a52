"""Wall time of the Exudyn model: the default answer with its error bars, deployments, cost per
step against n_el, Python callback cost.

    python bench/bench_models.py             # all four tables (about a minute)
    python bench/bench_models.py --repeats 7

Medians over repeats; deployment only (no post-lock-up run); m_T = 1, m_R = inf.
The convergence study is bench/convergence_models.py.
"""
import argparse
import math
import statistics
import time
import warnings

from boomdeploy import Case
from boomdeploy.models import deploy

warnings.simplefilter("ignore", DeprecationWarning)


def timed(repeats, **kw):
    """Median wall time of deploy(**kw) and the last result."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        d = deploy(**kw)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), d


def default_answers(repeats):
    print("0. the default answer with error bars, deploy(Case(k, zeta=0.02)) (target <= 1.5 s at k = 1)")
    print("   k      wall [s]  n_el  dtau     tau_D +- bar           w_lock +- bar          one run [s]  ratio")
    for k in (0.1, 1.0, 10.0):
        t, d = timed(repeats, case=Case(k=k, zeta=0.02))
        t1, _ = timed(repeats, case=Case(k=k, zeta=0.02), n_el=d.info["n_el"], dtau=d.info["dtau"], estimate=False)
        print(f"   {k:<6g} {t:8.3f}  {d.info['n_el']:4d}  {d.info['dtau']:<7g}  {d.tau_D:.6f} +- {d.errors.tau_D:.1e}  "
              f"{d.w_lock:+.6f} +- {d.errors.w_lock:.1e}  {t1:10.3f}  {t / t1:5.2f}")


def deployments(repeats):
    print("1. deployment, n_el = 16, dtau = 1e-3, zeta = 0 (target <= 0.15 s)")
    print("   k      wall [s]  steps  tau_D       reduced steps")
    for k in (0.1, 1.0, 10.0):
        t, d = timed(repeats, case=Case(k=k), n_el=16, dtau=1e-3, estimate=False)
        print(f"   {k:<6g} {t:8.3f}  {len(d.histories.tau) - 1:5d}  {d.tau_D:.6f}  {d.info['reduced_steps']}")


def per_step(repeats):
    print("2. cost per step against n_el, k = 1, zeta = 0.02, dtau = 1e-3")
    print("   n_el  n_ode2  wall [s]  steps  us/step  us/step/n_el")
    for n in (8, 16, 32, 64, 128):
        t, d = timed(repeats if n <= 64 else max(1, repeats // 2), case=Case(k=1.0, zeta=0.02),
                     n_el=n, dtau=1e-3, estimate=False)
        steps = len(d.histories.tau) - 1
        print(f"   {n:4d}  {d.info['n_ode2']:6d}  {t:8.3f}  {steps:5d}  {1e6 * t / steps:7.1f}  "
              f"{1e6 * t / steps / n:8.2f}   ({d.status.value}, reduced steps {d.info['reduced_steps']})")


def callback(repeats):
    case = Case(k=0.3, zeta=0.05)

    def law(theta, theta_dot):   # the Case's damper acts on top of the law (models.build.Spec)
        return case.k * (math.pi / 2 - theta)

    print("3. Python spring_law against the built-in C++ spring, k = 0.3, zeta = 0.05, dtau = 1e-3")
    print("   n_el  built-in [s]  spring_law [s]  ratio  |tau_D difference|")
    for n in (8, 16):
        t0, d0 = timed(repeats, case=case, n_el=n, dtau=1e-3, estimate=False)
        t1, d1 = timed(repeats, case=case, n_el=n, dtau=1e-3, estimate=False, spring_law=law)
        print(f"   {n:4d}  {t0:12.3f}  {t1:14.3f}  {t1 / t0:5.2f}  {abs(d1.tau_D - d0.tau_D):.1e}")


if __name__ == "__main__":
    p = argparse.ArgumentParser()
    p.add_argument("--repeats", type=int, default=5)
    a = p.parse_args()
    default_answers(a.repeats)
    deployments(a.repeats)
    per_step(a.repeats)
    callback(a.repeats)
