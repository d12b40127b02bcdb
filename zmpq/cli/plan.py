"""``zmpq plan``: plan a walk, write it as CSV and plot it."""

from __future__ import annotations

import argparse
import math
import os
import tempfile
from pathlib import Path

import numpy as np

from zmpq.biped import Biped
from zmpq.pattern import PLANNERS, plan_walk
from zmpq.plots.planning import plot_footprints, plot_zmp_and_com
from zmpq.walk_plan import WalkPlan


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``plan`` sub-command."""
    parser = subparsers.add_parser("plan", help="plan a walk: CSV of references and PNG plots")
    parser.add_argument("--robot", default="talos", help="robot name or TOML path")
    parser.add_argument("--steps", type=int, default=10, help="number of steps")
    parser.add_argument("--step-length", type=float, default=0.2, help="in m")
    parser.add_argument("--step-width", type=float, default=None, help="in m (default: stance)")
    parser.add_argument("--step-yaw", type=float, default=0.0, help="turn per step, in deg")
    parser.add_argument("--sideways", type=float, default=0.0, help="per step, in m, left > 0")
    parser.add_argument("--single-support", type=float, default=0.6, help="in s")
    parser.add_argument("--double-support", type=float, default=0.2, help="in s")
    parser.add_argument("--apex-height", type=float, default=0.05, help="swing apex, in m")
    parser.add_argument("--zmp-margin", type=float, default=0.02, help="in m")
    parser.add_argument("--dt", type=float, default=0.005, help="control period, in s")
    parser.add_argument("--planner", choices=PLANNERS, default="preview")
    parser.add_argument("--out", type=Path, default=Path("out/plan"), help="output directory")
    parser.add_argument("--quiet", action="store_true", help="print nothing on success")
    parser.set_defaults(run=run)


def write_csv(plan: WalkPlan, path: Path) -> Path:
    """Write ``plan.to_dataframe()`` to ``path`` through a temporary file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, suffix=".csv.tmp")
    os.close(handle)
    try:
        plan.to_dataframe().to_csv(temporary, index=False, float_format="%.9g")
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)
    return path


def summary(plan: WalkPlan) -> str:
    """One paragraph on the plan: duration, distance, ZMP tracking."""
    error = np.linalg.norm(plan.zmp_planned - plan.zmp_reference, axis=1)
    travel = plan.com_position[-1, :2] - plan.com_position[0, :2]
    return (
        f"{len(plan)} ticks of {plan.dt * 1000:g} ms ({plan.duration:.2f} s), "
        f"CoM travels [{travel[0]:+.3f}, {travel[1]:+.3f}] m; "
        f"|planned ZMP - reference| max {error.max() * 1000:.1f} mm, "
        f"RMS {np.sqrt(np.mean(error**2)) * 1000:.2f} mm"
    )


def run(args: argparse.Namespace) -> int:
    """Plan the walk and write ``plan.csv``, ``zmp_com.png``, ``footprints.png``."""
    biped = Biped.load(args.robot)
    plan = plan_walk(
        biped,
        steps=args.steps,
        step_length=args.step_length,
        dt=args.dt,
        step_width=args.step_width,
        step_yaw=math.radians(args.step_yaw),
        sideways=args.sideways,
        single_support_duration=args.single_support,
        double_support_duration=args.double_support,
        apex_height=args.apex_height,
        zmp_margin=args.zmp_margin,
        planner=args.planner,
    )
    out = Path(args.out)
    written = [
        write_csv(plan, out / "plan.csv"),
        plot_zmp_and_com(plan, out / "zmp_com.png"),
        plot_footprints(plan, out / "footprints.png", biped.sole_length, biped.sole_width),
    ]
    if not args.quiet:
        print(f"{biped.name}, {args.planner} planner: {summary(plan)}")
        for path in written:
            print(f"wrote {path}")
    return 0
