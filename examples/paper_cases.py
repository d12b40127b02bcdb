"""Reproduce the paper's Cases I-III quickly and read the workbooks back.

Runs forgetting Q-learning on the joint-angle task for each case (a few seeds
and episodes, so it takes seconds), writes the three workbooks of seed 0 into
``out/paper_cases/<case>/`` and prints, read back from the workbooks, how many
episodes reached the goal and where the last episode ended.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from zmpq.learning.paper import CASES, paper_env, paper_experiment
from zmpq.learning.runner import train_seeds
from zmpq.learning.workbooks import write_workbooks

EPISODES, SEEDS = 30, 3


def main() -> None:
    """Train, write and read back the workbooks of every case."""
    for name, case in CASES.items():
        records = train_seeds(paper_experiment(name, EPISODES), range(SEEDS), progress=False)
        labels = [f"{a:+g} deg" for a in case.actions_deg]
        out = Path("out") / "paper_cases" / name
        paths = write_workbooks(records, 0, out, labels, paper_env(name).angle_of)
        iterations = pd.read_excel(paths["iterations"], sheet_name="iterations")
        final = pd.read_excel(paths["final"], sheet_name="episodes")
        sheets = pd.ExcelFile(paths["intermediate"]).sheet_names
        print(
            f"case {name:<3} ({case.claim}): goal reached in "
            f"{int(iterations['reached_goal'].sum())}/{EPISODES} episodes, "
            f"last episode ended at state {int(final['final_state'].iloc[-1])} "
            f"after {int(iterations['iterations'].iloc[-1])} iterations; "
            f"{len(sheets)} sheets in {paths['intermediate']}"
        )


if __name__ == "__main__":
    main()
