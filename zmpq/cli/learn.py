"""``zmpq learn``: train the joint modules in a changing environment, or evaluate them."""

from __future__ import annotations

import argparse
import os
from dataclasses import replace
from pathlib import Path

import pandas as pd

from zmpq.exceptions import InvalidParameterError
from zmpq.joint_modules.evaluation import evaluate, format_table, save_evaluation
from zmpq.joint_modules.plots import plot_runs
from zmpq.joint_modules.scenarios import SCENARIOS, Scenario
from zmpq.joint_modules.settings import (
    ACTING,
    DEFAULT_OFFSET_EDGES,
    ModuleSettings,
    TrialSettings,
)
from zmpq.joint_modules.training import METHODS, LearningConfig, train_many
from zmpq.joint_modules.workbooks import write_workbooks
from zmpq.plants.disturbances import Payload
from zmpq.validation import positive

DEFAULT_EPISODES = 60
DEFAULT_SEEDS = 4
DEFAULT_EVALUATION_SEEDS = 20


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``learn`` sub-command."""
    parser = subparsers.add_parser(
        "learn", help="train the twelve joint modules while the environment changes"
    )
    parser.add_argument("--robot", default="talos", help="robot name or TOML path")
    parser.add_argument("--scenario", default="payload-shift", help=f"one of {SCENARIOS}")
    parser.add_argument("--episodes", type=int, default=DEFAULT_EPISODES)
    parser.add_argument(
        "--seeds",
        type=int,
        default=None,
        help=f"seeds 0..S-1 (default {DEFAULT_SEEDS}, {DEFAULT_EVALUATION_SEEDS} with --evaluate)",
    )
    parser.add_argument("--method", default="forgetting", help=f"one of {METHODS}")
    parser.add_argument(
        "--change-episode", type=int, default=None, help="episode of the change (default N/2)"
    )
    parser.add_argument(
        "--payload", default=None, help="payload after the change: MASS:X,Y,Z (kg, m in trunk)"
    )
    parser.add_argument("--tilt-deg", type=float, default=None, help="floor tilt, degrees")
    parser.add_argument("--push-force", type=float, default=None, help="periodic push, N")
    parser.add_argument("--duration", type=float, default=None, help="episode length, s")
    parser.add_argument(
        "--action-deg",
        type=float,
        default=None,
        help="offset increment of an action, degrees (actions -a, 0, +a; default 1); "
        "the offset bins scale with it",
    )
    parser.add_argument(
        "--acting",
        default=None,
        help=f"which modules act at a decision, one of {ACTING} (default one-per-axis)",
    )
    parser.add_argument("--processes", type=int, default=min(2, os.cpu_count() or 1))
    parser.add_argument("--evaluate", action="store_true", help="compare fixed/plain/forgetting")
    parser.add_argument("--out", default="out/learn", help="output directory")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(run=run)


def parse_payload(text: str) -> Payload:
    """``MASS:X,Y,Z`` (kg; m in the trunk frame) as a :class:`Payload`."""
    try:
        mass, offset = text.split(":")
        x, y, z = (float(value) for value in offset.split(","))
        return Payload(float(mass), (x, y, z))
    except ValueError as err:
        raise InvalidParameterError("--payload", text, "MASS:X,Y,Z, e.g. 10:0.05,0,0") from err


def with_action_step(modules: ModuleSettings, step_deg: float) -> ModuleSettings:
    """``modules`` with the actions ``-step, 0, +step`` (degrees) on a grid of
    ``step``, and the offset bin edges scaled from the default 1-degree grid."""
    positive("--action-deg", step_deg)
    scale = step_deg / ModuleSettings().offset_step_deg
    return replace(
        modules,
        actions_deg=(-step_deg, 0.0, step_deg),
        offset_step_deg=step_deg,
        max_offset_deg=max(modules.max_offset_deg, step_deg),
        offset_edges_deg=tuple(scale * edge for edge in DEFAULT_OFFSET_EDGES),
    )


def config_from_args(args: argparse.Namespace) -> LearningConfig:
    """The :class:`LearningConfig` the command line describes."""
    scenario = Scenario.named(args.scenario, args.episodes)
    changes: dict[str, object] = {}
    if args.change_episode is not None:
        changes["change_episode"] = args.change_episode
    if args.payload is not None:
        changes["payload_after"] = parse_payload(args.payload)
    if args.tilt_deg is not None:
        changes["tilt_deg"] = args.tilt_deg
    if args.push_force is not None:
        changes["push_force"] = args.push_force
    trial = TrialSettings() if args.duration is None else TrialSettings(duration=args.duration)
    modules = ModuleSettings()
    if args.action_deg is not None:
        modules = with_action_step(modules, args.action_deg)
    if args.acting is not None:
        modules = replace(modules, acting=args.acting)
    return LearningConfig(
        args.robot,
        replace(scenario, **changes),  # type: ignore[arg-type]
        args.episodes,
        method=args.method,
        modules=modules,
        trial=trial,
    )


def run(args: argparse.Namespace) -> int:
    """Train (or evaluate) and write the workbooks, CSV files and plots."""
    config = config_from_args(args)
    out = Path(args.out)
    show = False if args.quiet else None
    if args.evaluate:
        seeds = DEFAULT_EVALUATION_SEEDS if args.seeds is None else args.seeds
        _positive_seeds(seeds)
        evaluation = evaluate(config, seeds, args.processes, show_progress=show)
        paths = save_evaluation(evaluation, out)
        print(format_table(evaluation.table))
        print(f"wrote {paths['table']} and {paths['plot']}")
        return 0
    seeds = DEFAULT_SEEDS if args.seeds is None else args.seeds
    _positive_seeds(seeds)
    runs = train_many([(config, seed) for seed in range(seeds)], args.processes, show)
    for run_ in runs:
        write_workbooks(run_, out / f"seed_{run_.seed}", config.modules.actions_deg)
    episodes = pd.concat([run_.episodes for run_ in runs], ignore_index=True)
    tmp = out / f".episodes.{os.getpid()}.tmp"
    episodes.to_csv(tmp, index=False)
    os.replace(tmp, out / "episodes.csv")
    plot_runs(runs, config.scenario.change_episode, out)
    print(_report(episodes, config.scenario.change_episode))
    print(f"wrote {out}")
    return 0


def _positive_seeds(seeds: int) -> None:
    if seeds < 1:
        raise InvalidParameterError("--seeds", seeds, "an integer >= 1")


def _report(episodes: pd.DataFrame, change_episode: int) -> str:
    before = episodes[episodes["episode"] < change_episode]
    after = episodes[episodes["episode"] >= change_episode]
    lines = [f"change at episode {change_episode + 1} (1-based)"]
    for label, part in (("before", before), ("after", after)):
        lines.append(
            f"{label:<7} mean ZMP distance to centre {1000 * part['mean_gap_m'].mean():6.2f} mm, "
            f"least margin {1000 * part['min_margin_m'].min():6.1f} mm, "
            f"falls {int(part['fell'].sum())}, mean reward {part['mean_reward'].mean():.3f}"
        )
    return "\n".join(lines)
