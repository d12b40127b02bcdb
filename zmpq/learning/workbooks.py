"""The paper's three workbooks, for one chosen seed plus statistics over seeds.

* ``intermediate.xlsx``: one sheet per episode with every transition (present
  state, action, next state, reward, random value, time, distance to goal...),
  and a sheet ``all seeds`` with per-episode statistics over the seeds;
* ``final.xlsx``: per episode the final Q matrix with the policy and its
  actions (sheet ``q tables``), the mean random value, total reward and total
  time (sheet ``episodes``), and the statistics over seeds;
* ``iterations.xlsx``: each episode's iterations and duration (sheet
  ``iterations``), the per-seed summary and its statistics.

Each workbook has the same data as CSV beside it (see :mod:`zmpq.recording`).
Durations are simulated time (iterations times the step duration, in s), so a
seed always writes the same numbers.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from zmpq.exceptions import InvalidParameterError
from zmpq.learning.paper import episode_statistics, seed_summary, summary_statistics
from zmpq.learning.runner import RunRecord
from zmpq.recording import WorkbookWriter

WORKBOOKS = ("intermediate", "final", "iterations")
"""Stems of the three workbooks."""

TRANSITION_COLUMNS = (
    "step", "state", "action", "next_state", "reward", "random_value", "explored",
    "epsilon", "time", "distance_to_goal", "terminated", "truncated",
)  # fmt: skip
"""Columns of the per-episode sheets of the intermediate workbook (the episode
is the sheet name)."""


def q_table_frame(
    record: RunRecord,
    action_labels: Sequence[str],
    state_value: Callable[[int], float] | None = None,
) -> pd.DataFrame:
    """Long table of the Q matrix after each episode with its policies.

    ``greedy_*`` is the optimal policy of the table (argmax Q, lowest action on
    ties); ``policy_*`` is what the agent's exploit rule picks (the same for
    argmax-Q, the most-chosen action for the paper's rule).

    Args:
        record: One seed's run.
        action_labels: Name of each action (e.g. ``"+1 deg"``).
        state_value: Physical value of a state (e.g. its angle in degrees).
    """
    episodes, n_states, n_actions = record.q_tables.shape
    frame = pd.DataFrame(
        {
            "episode": np.repeat(np.arange(episodes), n_states),
            "state": np.tile(np.arange(n_states), episodes),
        }
    )
    if state_value is not None:
        frame["state_value"] = [state_value(s) for s in frame["state"]]
    flat = record.q_tables.reshape(-1, n_actions)
    for action, label in enumerate(action_labels):
        frame[f"Q({label})"] = flat[:, action]
    greedy = flat.argmax(axis=1)
    frame["greedy_action"] = greedy
    frame["greedy_label"] = [action_labels[int(a)] for a in greedy]
    policy = record.exploit_policies.reshape(-1)
    frame["policy_action"] = policy
    frame["policy_label"] = [action_labels[int(a)] for a in policy]
    return frame


def write_workbooks(
    records: Sequence[RunRecord],
    chosen_seed: int,
    out_dir: str | Path,
    action_labels: Sequence[str],
    state_value: Callable[[int], float] | None = None,
    shortest_steps: int = 10,
) -> dict[str, Path]:
    """Write the three workbooks (and CSVs) into ``out_dir``.

    Args:
        records: The runs of every seed.
        chosen_seed: The seed whose episodes and Q tables are written.
        out_dir: Directory of the workbooks.
        action_labels: Name of each action.
        state_value: Physical value of a state (e.g. its angle in degrees).
        shortest_steps: Iterations of the shortest path (for the seed summary).

    Returns:
        Path of each workbook by stem.

    Raises:
        InvalidParameterError: ``chosen_seed`` is not among the records.
    """
    by_seed = {record.seed: record for record in records}
    if chosen_seed not in by_seed:
        raise InvalidParameterError("seed", chosen_seed, f"one of {sorted(by_seed)}")
    chosen, out = by_seed[chosen_seed], Path(out_dir)
    statistics = episode_statistics(list(records))
    summary = seed_summary(list(records), shortest_steps=shortest_steps)
    paths = {stem: out / f"{stem}.xlsx" for stem in WORKBOOKS}
    with WorkbookWriter(paths["intermediate"]) as writer:
        for episode in chosen.episodes["episode"]:
            steps = chosen.steps[chosen.steps["episode"] == episode]
            transitions = steps[list(TRANSITION_COLUMNS)].reset_index(drop=True)
            writer.write(f"episode {episode + 1}", transitions)
        writer.write("all seeds", statistics)
    with WorkbookWriter(paths["final"]) as writer:
        writer.write("episodes", _with_policy(chosen, action_labels))
        writer.write("q tables", q_table_frame(chosen, action_labels, state_value))
        writer.write("all seeds", statistics)
    with WorkbookWriter(paths["iterations"]) as writer:
        writer.write("iterations", _iterations(chosen))
        writer.write("seeds", summary)
        writer.write("statistics", summary_statistics(summary))
    return paths


def _with_policy(record: RunRecord, action_labels: Sequence[str]) -> pd.DataFrame:
    frame = record.episodes.copy()
    frame["policy"] = [
        " ".join(action_labels[a] for a in policy) for policy in record.exploit_policies
    ]
    return frame


def _iterations(record: RunRecord) -> pd.DataFrame:
    episodes = record.episodes
    return pd.DataFrame(
        {
            "episode": episodes["episode"],
            "iterations": episodes["steps"],
            "reached_goal": episodes["reached_goal"],
            "duration_s": episodes["total_time"],
        }
    )
