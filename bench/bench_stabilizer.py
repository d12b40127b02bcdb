"""Benchmark: stabilizer tick time per QP backend and the simulation's real-time factor.

A tick is the controller's work in one control period: model update
(``computeAllTerms`` and frame quantities), QP build and QP solve. Each
backend drives the same Talos walk in the analytic plant at 1 kHz; the table
gives the median and 99th percentile tick time, the median backend time and
the real-time factor (simulated time / wall time of the whole closed loop,
plant and logging included). Targets apply to the default backend.
"""

from __future__ import annotations

import platform

import numpy as np
import qpsolvers

from zmpq.biped import Biped
from zmpq.pattern import plan_walk
from zmpq.simulation import simulate
from zmpq.stabilizer.settings import StabilizerSettings

STEPS = 4
TARGET_MEDIAN_US = 150.0
TARGET_P99_US = 500.0
TARGET_RTF = 3.0


def main() -> None:
    """Run the walk with every installed backend and print the table."""
    biped = Biped.load("talos")
    plan = plan_walk(biped, steps=STEPS, step_length=0.2, dt=0.001)
    default = StabilizerSettings().solver
    print(f"Talos, {STEPS}-step walk, {len(plan)} ticks at 1 kHz; {platform.processor()}")
    header = (
        f"{'backend':<10} {'tick med us':>11} {'tick p99 us':>11} {'QP med us':>9} "
        f"{'RTF':>6} {'fell':>5}  targets (default backend)"
    )
    print(header)
    print("-" * len(header))
    for solver in sorted(qpsolvers.available_solvers, key=lambda s: s != default):
        result = simulate(biped, plan, StabilizerSettings(solver=solver), progress=False)
        summary = result.summary
        median = 1e6 * summary["tick_time_median_s"]
        p99 = 1e6 * summary["tick_time_p99_s"]
        qp = 1e6 * float(np.median(result.log["qp_solve_time_s"]))
        rtf = summary["real_time_factor"]
        verdict = ""
        if solver == default:
            checks = (
                ("median", median <= TARGET_MEDIAN_US, f"<= {TARGET_MEDIAN_US:.0f} us"),
                ("p99", p99 <= TARGET_P99_US, f"<= {TARGET_P99_US:.0f} us"),
                ("RTF", rtf >= TARGET_RTF, f">= {TARGET_RTF:.0f}"),
            )
            verdict = ", ".join(
                f"{name} {limit} {'pass' if ok else 'FAIL'}" for name, ok, limit in checks
            )
        print(
            f"{solver:<10} {median:>11.0f} {p99:>11.0f} {qp:>9.0f} {rtf:>6.2f} "
            f"{summary['fell']!s:>5}  {verdict}"
        )


if __name__ == "__main__":
    main()
