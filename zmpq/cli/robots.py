"""``zmpq robots``: the table of bundled robots."""

from __future__ import annotations

import argparse

from zmpq.biped import Biped
from zmpq.description import known_robots


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``robots`` sub-command."""
    parser = subparsers.add_parser("robots", help="list the bundled robots")
    parser.set_defaults(run=run)


def robot_table() -> str:
    """A plain-text table of the bundled robots and their key numbers."""
    header = (
        f"{'robot':<10} {'nq':>3} {'nv':>3} {'mass kg':>8} {'CoM z m':>8} "
        f"{'sole m':>13} {'mu':>4}  description"
    )
    rows = [header, "-" * len(header)]
    for name in known_robots():
        biped = Biped.load(name)
        com = biped.com(biped.reference_configuration())
        sole = f"{biped.sole_length:.3f}x{biped.sole_width:.3f}"
        rows.append(
            f"{name:<10} {biped.nq:>3} {biped.nv:>3} {biped.mass:>8.2f} {com[2]:>8.3f} "
            f"{sole:>13} {biped.friction:>4.2f}  {biped.description.description}"
        )
    return "\n".join(rows)


def run(args: argparse.Namespace) -> int:
    """Print the robot table."""
    print(robot_table())
    return 0
