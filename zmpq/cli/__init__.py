"""The ``zmpq`` command line: one sub-command per module of this package."""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from zmpq.exceptions import ZmpqError

COMMANDS = ("robots", "stand", "plan", "walk", "paper", "compare", "learn")
"""Sub-command modules of :mod:`zmpq.cli`; each defines ``register(subparsers)``."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``zmpq`` command with every sub-command."""
    parser = argparse.ArgumentParser(
        prog="zmpq", description="Biped walking control with ZMP, QP and Q-learning."
    )
    subparsers = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"zmpq.cli.{name}").register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``zmpq`` command.

    Returns:
        Exit code: 0 on success, 2 on a zmpq error (bad input), 130 when
        interrupted.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.run(args) or 0)
    except ZmpqError as err:
        print(f"zmpq {args.command}: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"zmpq {args.command}: interrupted", file=sys.stderr)
        return 130
