"""Benchmark: time to plan a 10-step Talos walk at 5 ms, preview control vs PlaCo.

Both planners get the same footsteps. Reported: the median over repeats of
the whole ``plan()`` call (ZMP reference, CoM, swing feet, WalkPlan), the
preview gains being computed once beforehand as a controller would, and
separately the gain computation and the CoM pass alone. Target: the preview
planner plans the walk in at most 3 ms.

OpenBLAS is limited to one thread (unless the environment says otherwise):
these are 4x4 problems, and on a shared 2-core machine its worker threads
multiply the time of a Riccati solve by twenty.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import platform
import timeit
from collections.abc import Callable
from importlib.metadata import version

import numpy as np

from zmpq.biped import Biped
from zmpq.footsteps import WalkParameters
from zmpq.pattern import robot_footsteps
from zmpq.planners.placo_planner import PlacoPlanner
from zmpq.planners.preview_planner import PreviewPlanner
from zmpq.preview import PreviewGains, preview_trajectory
from zmpq.zmp_reference import zmp_reference

DT = 0.005
STEPS = 10
TARGET_MS = 3.0


def timing_ms(call: Callable[[], object], repeats: int) -> tuple[float, float]:
    """Median and minimum wall time of ``call`` over ``repeats`` runs, in ms."""
    times = np.array(timeit.repeat(call, repeat=repeats, number=1)) * 1e3
    return float(np.median(times)), float(times.min())


def main() -> None:
    """Run the benchmark and print the table."""
    biped = Biped.load("talos")
    footsteps = robot_footsteps(biped, WalkParameters(steps=STEPS))
    com = biped.com(biped.reference_configuration())
    height = float(com[2])
    preview = PreviewPlanner()
    reference = zmp_reference(footsteps, DT)
    gains = preview.gains(DT, height)
    placo_50 = PlacoPlanner(biped, timestep=0.05)
    placo_20 = PlacoPlanner(biped, timestep=0.02)
    rows = [
        (
            "preview: plan_with_gains() (gains reused)",
            timing_ms(lambda: preview.plan_with_gains(footsteps, com, gains), 50),
            TARGET_MS,
        ),
        (
            "preview: plan() incl. gains",
            timing_ms(lambda: preview.plan(footsteps, com, DT), 20),
            None,
        ),
        (
            "preview: gains (DARE + 320 preview gains)",
            timing_ms(lambda: PreviewGains.compute(DT, height), 20),
            None,
        ),
        (
            "preview: CoM pass only",
            timing_ms(lambda: preview_trajectory(gains, reference.zmp), 50),
            None,
        ),
        (
            "preview: plan() at 1 ms incl. 1600 gains",
            timing_ms(lambda: preview.plan(footsteps, com, 0.001), 10),
            None,
        ),
        (
            "PlaCo WPG: plan() (50 ms pendulum)",
            timing_ms(lambda: placo_50.plan(footsteps, com, DT), 10),
            None,
        ),
        (
            "PlaCo WPG: plan() (20 ms pendulum)",
            timing_ms(lambda: placo_20.plan(footsteps, com, DT), 5),
            None,
        ),
    ]
    ticks = len(reference)
    print(
        f"Planning benchmark: {STEPS}-step Talos walk, {ticks} ticks of {DT * 1e3:g} ms; "
        f"{platform.machine()}, python {platform.python_version()}, placo {version('placo')}"
    )
    print(
        f"load average {os.getloadavg()[0]:.2f}, "
        f"OpenBLAS threads {os.environ['OPENBLAS_NUM_THREADS']}"
    )
    print(f"{'call':<45} {'median ms':>10} {'min ms':>8} {'target ms':>10} {'':>5}")
    for name, (median, fastest), target in rows:
        verdict = "" if target is None else ("ok" if median <= target else "MISS")
        target_text = "" if target is None else f"{target:.1f}"
        print(f"{name:<45} {median:>10.2f} {fastest:>8.2f} {target_text:>10} {verdict:>5}")


if __name__ == "__main__":
    main()
