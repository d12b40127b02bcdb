"""``zmpq compare``: forgetting Q-learning vs Q-learning vs Dyna-Q+ on a change."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from zmpq.exceptions import InvalidParameterError
from zmpq.learning.compare import SCENARIOS, compare, format_table
from zmpq.plots.learning import plot_comparison, plot_reward_curves


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``compare`` sub-command."""
    parser = subparsers.add_parser(
        "compare",
        help="compare forgetting Q-learning with baselines on a changing task",
    )
    parser.add_argument("--env", required=True, choices=sorted(SCENARIOS), help="changing task")
    parser.add_argument("--seeds", type=int, default=30, help="number of seeds (0..N-1)")
    parser.add_argument("--out", type=Path, default=Path("out/compare"), help="output directory")
    parser.add_argument(
        "--value-forgetting", type=float, default=0.95, help="factor of forgetting Q"
    )
    parser.add_argument("--processes", type=int, default=2, help="worker processes")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Run the comparison, write the table (CSV) and plot, print the table."""
    if args.seeds < 1:
        raise InvalidParameterError("seeds", args.seeds, "an integer >= 1")
    result = compare(
        args.env,
        range(args.seeds),
        processes=args.processes,
        progress=False if args.quiet else None,
        value_forgetting=args.value_forgetting,
    )
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    frames = ((result.table, "table"), (result.runs, "runs"), (result.curves, "curves"))
    for frame, stem in frames:
        temporary = out / f".{args.env}-{stem}.csv.tmp"
        frame.to_csv(temporary, index=False)
        os.replace(temporary, out / f"{args.env}-{stem}.csv")
    plot_comparison(result.table, out / f"{args.env}.png")
    plot_reward_curves(result.curves, out / f"{args.env}-curves.png")
    print(f"{args.env}, {args.seeds} seeds (mean or proportion [95% CI]):")
    print(format_table(result.table))
    print(f"written to {out}")
    return 0
