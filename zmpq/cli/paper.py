"""``zmpq paper``: reproduce one of the paper's cases and write its workbooks."""

from __future__ import annotations

import argparse
from pathlib import Path

from zmpq.exceptions import InvalidParameterError
from zmpq.learning.exploration import EXPLOIT_RULES, READINGS
from zmpq.learning.paper import (
    CASES,
    PaperSetup,
    episode_statistics,
    paper_case,
    paper_env,
    paper_experiment,
    seed_summary,
    shortest_steps,
    summary_statistics,
)
from zmpq.learning.runner import train_seeds
from zmpq.learning.workbooks import write_workbooks
from zmpq.plots.learning import plot_episodes, plot_seed_statistics


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``paper`` sub-command."""
    parser = subparsers.add_parser(
        "paper", help="reproduce a case of the forgetting Q-learning paper"
    )
    parser.add_argument("--case", required=True, choices=sorted(CASES), help="the paper's case")
    parser.add_argument("--episodes", type=int, default=100, help="episodes per seed")
    parser.add_argument("--seeds", type=int, default=30, help="number of seeds (0..N-1)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the workbooks")
    parser.add_argument("--out", type=Path, default=Path("out/paper"), help="output directory")
    parser.add_argument(
        "--reading", choices=READINGS, default=PaperSetup.reading, help="epsilon test"
    )
    parser.add_argument(
        "--exploit", choices=EXPLOIT_RULES, default=PaperSetup.exploit, help="exploit rule"
    )
    parser.add_argument("--gamma", type=float, default=PaperSetup.gamma, help="discount")
    parser.add_argument(
        "--goal", type=float, default=PaperSetup.goal_deg, help="goal angle, in deg"
    )
    parser.add_argument("--max-steps", type=int, default=PaperSetup.max_steps, help="iteration cap")
    parser.add_argument(
        "--value-forgetting",
        type=float,
        default=PaperSetup.value_forgetting,
        help="value-forgetting factor (1: none)",
    )
    parser.add_argument("--processes", type=int, default=2, help="worker processes")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Train every seed, write the workbooks and plots, print the summary."""
    if args.seeds < 1:
        raise InvalidParameterError("seeds", args.seeds, "an integer >= 1")
    if not 0 <= args.seed < args.seeds:
        raise InvalidParameterError("seed", args.seed, f"in [0, {args.seeds - 1}]")
    setup = PaperSetup(
        reading=args.reading,
        exploit=args.exploit,
        gamma=args.gamma,
        goal_deg=args.goal,
        max_steps=args.max_steps,
        value_forgetting=args.value_forgetting,
    )
    experiment = paper_experiment(args.case, args.episodes, setup)
    records = train_seeds(
        experiment,
        range(args.seeds),
        processes=args.processes,
        progress=False if args.quiet else None,
        description=f"case {args.case}",
    )
    out = Path(args.out)
    labels = [f"{a:+g} deg" for a in paper_case(args.case).actions_deg]
    shortest = shortest_steps(setup)
    angle_of = paper_env(args.case, setup).angle_of
    write_workbooks(records, args.seed, out, labels, angle_of, shortest_steps=shortest)
    chosen = next(r for r in records if r.seed == args.seed)
    plot_episodes(chosen.steps, chosen.episodes, out / "episodes.png")
    plot_seed_statistics(episode_statistics(records), out / "seeds.png")
    table = summary_statistics(seed_summary(records, shortest_steps=shortest))
    print(f"case {args.case} ({paper_case(args.case).claim}), {args.seeds} seeds:")
    print(table.to_string(index=False, float_format=lambda x: f"{x:.3f}"))
    print(f"written to {out}")
    return 0
