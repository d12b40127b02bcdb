"""``zmpq walk``: plan a walk, stabilize it in the analytic plant, save and plot it."""

from __future__ import annotations

import argparse
from pathlib import Path

from zmpq.biped import Biped
from zmpq.exceptions import InvalidParameterError
from zmpq.pattern import plan_walk
from zmpq.plants.disturbances import AXES, Payload, Push
from zmpq.plots.walk import plot_walk
from zmpq.simulation import format_summary, save_result, simulate
from zmpq.stabilizer.settings import StabilizerSettings
from zmpq.stabilizer.solve import check_solver


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``walk`` sub-command."""
    parser = subparsers.add_parser("walk", help="walk in the analytic plant with the QP stabilizer")
    parser.add_argument("--robot", default="talos", help="robot name or TOML path")
    parser.add_argument("--steps", type=int, default=20, help="number of steps")
    parser.add_argument("--step-length", type=float, default=0.2, help="step length, in m")
    parser.add_argument("--dt", type=float, default=0.001, help="control period, in s")
    parser.add_argument(
        "--push",
        action="append",
        default=[],
        metavar="START:AXIS:FORCE:DURATION",
        help="push on the trunk: start s, axis x|y|z, force N (signed), duration s",
    )
    parser.add_argument(
        "--payload", default=None, metavar="MASS:X,Y,Z", help="payload kg at an offset in m"
    )
    parser.add_argument("--solver", default=StabilizerSettings.solver, help="QP backend")
    parser.add_argument("--out", default="out/walk", help="output directory")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(run=run)


def parse_push(text: str) -> Push:
    """A :class:`Push` from ``"start_s:axis:force_N:duration_s"`` (e.g. ``"4.0:y:80:0.1"``).

    Raises:
        InvalidParameterError: Malformed string, unknown axis or bad number.
    """
    valid = "START:AXIS:FORCE:DURATION, e.g. 4.0:y:80:0.1, AXIS in x|y|z"
    parts = text.split(":")
    if len(parts) != 4 or parts[1] not in AXES:
        raise InvalidParameterError("--push", text, valid)
    try:
        start, force, duration = float(parts[0]), float(parts[2]), float(parts[3])
    except ValueError as err:
        raise InvalidParameterError("--push", text, valid) from err
    return Push(force=force, direction=parts[1], start=start, duration=duration)


def parse_payload(text: str) -> Payload:
    """A :class:`Payload` from ``"mass_kg:x,y,z"`` (offset in the trunk frame, in m).

    Raises:
        InvalidParameterError: Malformed string or bad number.
    """
    valid = "MASS:X,Y,Z with MASS > 0 in kg and X,Y,Z in m, e.g. 10:0.05,0,0.2"
    mass_text, _, offset_text = text.partition(":")
    offset_parts = offset_text.split(",")
    if len(offset_parts) != 3:
        raise InvalidParameterError("--payload", text, valid)
    try:
        mass = float(mass_text)
        offset = (float(offset_parts[0]), float(offset_parts[1]), float(offset_parts[2]))
    except ValueError as err:
        raise InvalidParameterError("--payload", text, valid) from err
    if not mass > 0.0:
        raise InvalidParameterError("--payload", text, valid)
    return Payload(mass=mass, offset_in_trunk=offset)


def run(args: argparse.Namespace) -> int:
    """Plan, simulate, save the log, summary and plots, print the summary."""
    pushes = [parse_push(text) for text in args.push]
    payload = parse_payload(args.payload) if args.payload else None
    settings = StabilizerSettings(solver=check_solver(args.solver))
    biped = Biped.load(args.robot)
    plan = plan_walk(biped, steps=args.steps, step_length=args.step_length, dt=args.dt)
    result = simulate(
        biped,
        plan,
        settings,
        pushes=pushes,
        payload=payload,
        progress=False if args.quiet else None,
    )
    out = Path(args.out)
    paths = save_result(result, out)
    paths.update(plot_walk(result.log, plan, biped.sole_length, biped.sole_width, out))
    print(format_summary(result.summary))
    print(f"wrote {', '.join(str(path) for path in paths.values())}")
    return 1 if result.summary["fell"] else 0
