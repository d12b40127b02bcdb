"""The three workbooks of a training run, as in the paper's experiments.

* ``intermediate.xlsx``: one sheet per episode, one row per decision step:
  the step, the mean measured ZMP, its gap to the polygon centre, the least
  margin, the reward, then a column group per module (state, whether it
  acted, action, offset, reward, next state, random draw, explored; action
  and draw are empty for a module that held its offset).
* ``final.xlsx``: a ``summary`` sheet (per episode: total and mean reward,
  mean gap, least margin, fall, epsilon, final offsets), then one sheet per
  episode with each module's Q table at the end of the episode and its greedy
  policy (a column group per module, one row per state).
* ``iterations.xlsx``: per episode, the decision steps run, the simulated and
  wall-clock durations.

Each workbook is also written as CSV (one file per sheet) through
:class:`~zmpq.recording.WorkbookWriter`, atomically.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from zmpq.joint_modules.training import TrainingRun
from zmpq.recording import WorkbookWriter

WORKBOOKS = ("intermediate", "final", "iterations")
"""Stems of the three workbooks."""

ITERATION_COLUMNS = ("episode", "changed", "decisions", "fell", "sim_time_s", "wall_time_s")


def q_table_frame(run: TrainingRun, episode: int, actions_deg: tuple[float, ...]) -> pd.DataFrame:
    """Q tables and greedy actions of every module at the end of ``episode``."""
    tables = run.q_tables[episode]
    rows = max((len(table) for table in tables.values()), default=0)
    columns: dict[tuple[str, str], np.ndarray] = {("state", "index"): np.arange(rows)}
    for name, table in tables.items():
        padded = np.full((rows, table.shape[1]), np.nan)
        padded[: len(table)] = table
        for action, step in enumerate(actions_deg):
            columns[(name, f"q[{step:+g} deg]")] = padded[:, action]
        greedy = np.full(rows, np.nan)
        greedy[: len(table)] = np.asarray(actions_deg)[np.argmax(table, axis=1)]
        columns[(name, "greedy_deg")] = greedy
    frame = pd.DataFrame(dict(enumerate(columns.values())))
    frame.columns = pd.MultiIndex.from_tuples(list(columns))
    return frame


def write_workbooks(
    run: TrainingRun, directory: str | Path, actions_deg: tuple[float, ...]
) -> dict[str, Path]:
    """Write the three workbooks (and their CSV copies) of ``run`` into ``directory``.

    Returns:
        The workbook paths keyed by :data:`WORKBOOKS`.
    """
    out = Path(directory)
    paths = {stem: out / f"{stem}.xlsx" for stem in WORKBOOKS}
    with WorkbookWriter(paths["intermediate"]) as book:
        for episode, frame in enumerate(run.transitions):
            book.write(f"episode {episode + 1}", frame)
    with WorkbookWriter(paths["final"]) as book:
        book.write("summary", run.episodes)
        if run.method != "fixed":
            for episode in range(len(run.q_tables)):
                book.write(f"Q episode {episode + 1}", q_table_frame(run, episode, actions_deg))
    with WorkbookWriter(paths["iterations"]) as book:
        book.write("iterations", run.episodes[list(ITERATION_COLUMNS)])
    return paths
