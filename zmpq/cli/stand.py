"""``zmpq stand``: the standing ZMP report of a robot."""

from __future__ import annotations

import argparse

import numpy as np

from zmpq.biped import Biped


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``stand`` sub-command."""
    parser = subparsers.add_parser(
        "stand", help="report the ZMP and support margin of the standing robot"
    )
    parser.add_argument("--robot", default="talos", help="robot name or TOML path")
    parser.set_defaults(run=run)


def standing_report(biped: Biped) -> str:
    """Static ZMP, CoM projection and margins at the reference posture."""
    q = biped.reference_configuration()
    zero = np.zeros(biped.nv)
    com = biped.com(q)
    zmp = biped.zmp(q, zero, zero)
    lines = [
        f"robot {biped.name}: {biped.mass:.2f} kg, {len(biped.joint_names)} leg joints",
        f"CoM              [{com[0]:+.4f}, {com[1]:+.4f}, {com[2]:+.4f}] m",
        f"ZMP (static)     [{zmp[0]:+.4f}, {zmp[1]:+.4f}] m  "
        f"(CoM projection to {np.linalg.norm(zmp - com[:2]):.1e} m)",
    ]
    for contacts in (("left", "right"), ("left",), ("right",)):
        polygon = biped.support_polygon(q, contacts)
        margin = polygon.margin(zmp)
        state = "inside" if margin >= 0 else "OUTSIDE"
        lines.append(
            f"margin {'+'.join(contacts):<11} {margin * 1000:+8.1f} mm  {state}"
            f"  (polygon area {polygon.area * 1e4:.1f} cm^2)"
        )
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Print the standing report."""
    print(standing_report(Biped.load(args.robot)))
    return 0
