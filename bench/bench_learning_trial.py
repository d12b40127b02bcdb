"""Benchmark: cost of a learning episode, and whether a coarse control period changes it.

One default standing episode of the joint modules (payload-shift, payload on,
same seed, so the same actions while the ZMP stays in the same bins) is run
at 1 kHz and at coarser control periods. Printed per period: wall time per
episode, ticks per second, and the largest difference of the per-decision
mean ZMP gap from the 1 kHz run. Targets: the gap within 0.1 mm of 1 kHz,
and the default ``zmpq learn`` run (60 episodes x 4 seeds on 2 processes)
estimated at most 600 s from the default period's episode cost.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from zmpq.biped import Biped
from zmpq.cli.learn import DEFAULT_EPISODES, DEFAULT_SEEDS
from zmpq.joint_modules.layer import JointModuleLayer
from zmpq.joint_modules.scenarios import Scenario
from zmpq.joint_modules.settings import ModuleSettings, TrialSettings
from zmpq.joint_modules.trial import run_episode

PERIODS = (0.001, 0.005, 0.01, 0.02)
GAP_TOLERANCE = 1e-4
BUDGET = 600.0
PROCESSES = 2


def episode(biped: Biped, dt: float) -> tuple[float, np.ndarray]:
    """Wall time (s) and per-decision gaps (m) of one episode at period ``dt``."""
    settings = ModuleSettings()
    layer = JointModuleLayer(biped, settings, seed=3)
    start = time.perf_counter()
    result = run_episode(
        biped,
        layer,
        Scenario("payload-shift", 0),
        0,
        replace(TrialSettings(), dt=dt),
        settings.reward_alpha,
    )
    return time.perf_counter() - start, result.transitions[("zmp", "gap_m")].to_numpy()


def main() -> None:
    """Run the benchmark and print the table."""
    biped = Biped.load("talos")
    default_dt = TrialSettings().dt
    rows, reference = [], None
    for dt in PERIODS:
        wall, gaps = episode(biped, dt)
        reference = gaps if reference is None else reference
        rows.append(
            (dt, wall, TrialSettings().duration / dt / wall, np.abs(gaps - reference).max())
        )
    header = ("period ms", "episode s", "ticks/s", "gap diff mm", "target")
    print(" ".join(f"{h:>{w}}" for h, w in zip(header, (9, 10, 8, 12, 8), strict=True)), "result")
    for dt, wall, rate, difference in rows:
        verdict = "pass" if difference <= GAP_TOLERANCE else "FAIL"
        print(
            f"{dt * 1000:9.0f} {wall:10.2f} {rate:8.0f} {difference * 1000:12.4f} "
            f"{GAP_TOLERANCE * 1000:8.1f} {verdict}"
        )
    wall = next(w for dt, w, _, _ in rows if dt == default_dt)
    estimate = DEFAULT_EPISODES * DEFAULT_SEEDS * wall / PROCESSES
    verdict = "pass" if estimate <= BUDGET else "FAIL"
    print(
        f"default zmpq learn ({DEFAULT_EPISODES} episodes x {DEFAULT_SEEDS} seeds, "
        f"{PROCESSES} processes, {default_dt * 1000:.0f} ms): about {estimate:.0f} s, "
        f"target {BUDGET:.0f} s: {verdict}"
    )


if __name__ == "__main__":
    main()
