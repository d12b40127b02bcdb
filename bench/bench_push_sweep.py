"""Benchmark: largest survived push per direction, as a fraction of the ankle bound.

The ankle-strategy impulse bound is :math:`m \\omega d` with
:math:`\\omega = \\sqrt{g / z_c}` and :math:`d` the distance from the standing
CoM projection to the double-support polygon edge in the push direction. A
0.1 s push on the trunk is bisected (6 halvings between 0 and 2 bounds) for
Talos standing and while walking (push at the start of the second single
support of a 4-step walk; same bound for comparison), in the analytic plant
and in MuJoCo, printed side by side. Targets: standing pushes survived up to
at least 0.8 of the bound in the analytic plant, 0.5 in MuJoCo.
"""

from __future__ import annotations

import numpy as np

from zmpq.balance import ankle_impulse_bound
from zmpq.biped import Biped
from zmpq.pattern import plan_walk
from zmpq.plants.disturbances import Push
from zmpq.plants.registry import PLANTS, create_plant
from zmpq.simulation import simulate
from zmpq.walk_plan import WalkPlan

DURATION = 0.1
DIRECTIONS = {
    "forward": (1.0, 0.0),
    "backward": (-1.0, 0.0),
    "left": (0.0, 1.0),
    "right": (0.0, -1.0),
}
TARGETS = {"analytic": 0.8, "mujoco": 0.5}
HALVINGS = 6


def survives(biped: Biped, plan: WalkPlan, push: Push, plant: str) -> bool:
    """Whether the closed loop finishes ``plan`` without a fall."""
    simulated = create_plant(plant, biped, pushes=[push])
    return not simulate(biped, plan, plant=simulated, progress=False).summary["fell"]


def largest_fraction(
    biped: Biped, plan: WalkPlan, unit: np.ndarray, bound: float, start: float, plant: str
) -> float:
    """Bisect the largest survived impulse, as a fraction of ``bound``."""
    low, high = 0.0, 2.0
    for _ in range(HALVINGS):
        middle = 0.5 * (low + high)
        push = Push(middle * bound / DURATION, (*unit, 0.0), start=start, duration=DURATION)
        low, high = (middle, high) if survives(biped, plan, push, plant) else (low, middle)
    return low


def walking_push_start(plan: WalkPlan) -> float:
    """Start time of the second single-support phase of ``plan``, in s."""
    single = plan.contact != "double"
    starts = np.flatnonzero(single & ~np.r_[False, single[:-1]])
    return float(plan.time[starts[1]])


def main() -> None:
    """Run the sweeps and print the table."""
    biped = Biped.load("talos")
    q = biped.reference_configuration()
    placements = biped.foot_placements(q)
    standing = WalkPlan.standing(
        biped.com(q), placements["left"].translation, placements["right"].translation, 2.0, 0.001
    )
    walking = plan_walk(biped, steps=4, step_length=0.2, dt=0.001)
    walk_start = walking_push_start(walking)
    print(f"Talos, {DURATION} s pushes on the trunk; fractions of m*omega*d")
    header = (
        f"{'direction':<9} {'bound N s':>9} | {'analytic':>8} {'walking':>8} | "
        f"{'mujoco':>8} {'walking':>8} | standing targets {TARGETS['analytic']} / "
        f"{TARGETS['mujoco']}"
    )
    print(header)
    print("-" * len(header))
    for name, direction in DIRECTIONS.items():
        unit = np.array(direction)
        bound = ankle_impulse_bound(biped, unit)
        row = f"{name:<9} {bound:>9.1f}"
        verdicts = []
        for plant in PLANTS:
            stand = largest_fraction(biped, standing, unit, bound, 0.3, plant)
            walk = largest_fraction(biped, walking, unit, bound, walk_start, plant)
            row += f" | {stand:>8.2f} {walk:>8.2f}"
            verdicts.append("pass" if stand >= TARGETS[plant] else "FAIL")
        print(f"{row} | {' / '.join(verdicts)}")


if __name__ == "__main__":
    main()
