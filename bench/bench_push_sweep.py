"""Benchmark: largest survived push per direction, as a fraction of the ankle bound.

The ankle-strategy impulse bound is :math:`m \\omega d` with
:math:`\\omega = \\sqrt{g / z_c}` and :math:`d` the distance from the standing
CoM projection to the double-support polygon edge in the push direction. A
0.1 s push on the trunk is bisected (6 halvings between 0 and 2 bounds) for
Talos standing and while walking (push at the start of the second single
support of a 4-step walk; same bound for comparison). Target: standing
pushes survived up to at least 0.8 of the bound.
"""

from __future__ import annotations

import math

import numpy as np

from zmpq.biped import Biped
from zmpq.pattern import plan_walk
from zmpq.plants.disturbances import Push
from zmpq.simulation import simulate
from zmpq.walk_plan import WalkPlan
from zmpq.zmp import GRAVITY

DURATION = 0.1
DIRECTIONS = {
    "forward": (1.0, 0.0),
    "backward": (-1.0, 0.0),
    "left": (0.0, 1.0),
    "right": (0.0, -1.0),
}
TARGET = 0.8
HALVINGS = 6


def ankle_bound(biped: Biped, direction: np.ndarray) -> float:
    """:math:`m \\omega d` of the standing robot along ``direction``, in N s."""
    q = biped.reference_configuration()
    com = biped.com(q)
    polygon = biped.support_polygon(q)
    distances = np.linspace(0.0, 0.5, 5001)
    d = distances[np.argmin([polygon.contains(com[:2] + s * direction) for s in distances])]
    return biped.mass * math.sqrt(GRAVITY / com[2]) * d


def survives(biped: Biped, plan: WalkPlan, push: Push) -> bool:
    """Whether the closed loop finishes ``plan`` without a fall."""
    return not simulate(biped, plan, pushes=[push], progress=False).summary["fell"]


def largest_fraction(
    biped: Biped, plan: WalkPlan, unit: np.ndarray, bound: float, start: float
) -> float:
    """Bisect the largest survived impulse, as a fraction of ``bound``."""
    low, high = 0.0, 2.0
    for _ in range(HALVINGS):
        middle = 0.5 * (low + high)
        push = Push(middle * bound / DURATION, (*unit, 0.0), start=start, duration=DURATION)
        low, high = (middle, high) if survives(biped, plan, push) else (low, middle)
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
    header = (
        f"{'direction':<9} {'bound N s':>9} {'standing':>9} {'walking':>8}  "
        f"target standing >= {TARGET}"
    )
    print(f"Talos, {DURATION} s pushes on the trunk; fractions of m*omega*d")
    print(header)
    print("-" * len(header))
    for name, direction in DIRECTIONS.items():
        unit = np.array(direction)
        bound = ankle_bound(biped, unit)
        stand = largest_fraction(biped, standing, unit, bound, start=0.3)
        walk = largest_fraction(biped, walking, unit, bound, start=walk_start)
        verdict = "pass" if stand >= TARGET else "FAIL"
        print(f"{name:<9} {bound:>9.1f} {stand:>9.2f} {walk:>8.2f}  {verdict}")


if __name__ == "__main__":
    main()
