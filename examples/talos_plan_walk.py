"""Plan a Talos walk with Kajita's preview control and PlaCo, compare, plot."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from zmpq.biped import Biped
from zmpq.pattern import plan_walk
from zmpq.plots.planning import plot_footprints, plot_zmp_and_com


def main() -> None:
    """Plan eight 0.2 m steps turning 5 degrees each, with both planners."""
    biped = Biped.load("talos")
    walk = {"steps": 8, "step_length": 0.2, "step_yaw": np.radians(5.0), "dt": 0.005}
    preview = plan_walk(biped, **walk)
    placo = plan_walk(biped, planner="placo", **walk)

    error = np.linalg.norm(preview.zmp_planned - preview.zmp_reference, axis=1)  # [m]
    gap = np.linalg.norm(preview.com_position - placo.com_position, axis=1)  # [m]
    print(f"walk of {preview.duration:.2f} s, {len(preview)} ticks of {preview.dt * 1e3:g} ms")
    print(f"preview: planned ZMP within {error.max() * 1e3:.1f} mm of the reference")
    print(f"preview vs PlaCo CoM: max {gap.max() * 1e3:.1f} mm, mean {gap.mean() * 1e3:.1f} mm")
    for name, plan in (("preview", preview), ("placo", placo)):
        end = plan.com_position[-1]
        print(f"{name:<8} CoM ends at [{end[0]:+.3f}, {end[1]:+.3f}] m")
        plot_zmp_and_com(plan, Path(f"{name}_zmp_com.png"))
        plot_footprints(plan, Path(f"{name}_footprints.png"), biped.sole_length, biped.sole_width)
    print("wrote preview_*.png and placo_*.png")


if __name__ == "__main__":
    main()
