"""Benchmark: 100 episodes of 200 steps written to the paper's three workbooks.

Target: at most 3 s (wall time) for the three workbooks and their CSVs (one
chosen seed, plus statistics over 30 seeds). Prints a table with a pass/fail
word; the CPU time is printed too, since a loaded machine inflates wall time.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

from zmpq.learning.runner import STEP_COLUMNS, RunRecord, episode_table
from zmpq.learning.workbooks import write_workbooks

EPISODES, STEPS, SEEDS, STATES = 100, 200, 30, 11
TARGET_S = 3.0


def synthetic_record(seed: int) -> RunRecord:
    """A run of EPISODES full-length episodes with random transitions."""
    rng = np.random.default_rng(seed)
    n = EPISODES * STEPS
    state = rng.integers(0, STATES - 1, n)
    action = rng.integers(0, 2, n)
    columns = {
        "episode": np.repeat(np.arange(EPISODES), STEPS),
        "step": np.tile(np.arange(STEPS), EPISODES),
        "state": state,
        "action": action,
        "next_state": state + action,
        "reward": np.exp(-0.9 * (STATES - 1 - state - action)),
        "random_value": rng.random(n),
        "explored": rng.random(n) < 0.3,
        "epsilon": np.repeat(0.5 * 0.98 ** np.arange(EPISODES), STEPS),
        "time": np.tile(np.arange(1, STEPS + 1) * 0.01, EPISODES),
        "distance_to_goal": (STATES - 1 - state - action).astype(float),
        "terminated": np.zeros(n, dtype=bool),
        "truncated": np.tile(np.arange(STEPS) == STEPS - 1, EPISODES),
        "changed": np.zeros(n, dtype=bool),
    }
    steps = pd.DataFrame(columns)[list(STEP_COLUMNS)]
    q_tables = rng.random((EPISODES, STATES, 2))
    return RunRecord(seed, steps, episode_table(steps), q_tables, q_tables.argmax(axis=2))


def main() -> int:
    records = [synthetic_record(seed) for seed in range(SEEDS)]
    with tempfile.TemporaryDirectory() as out:
        start, start_cpu = time.perf_counter(), time.process_time()
        paths = write_workbooks(records, 0, out, ["+0 deg", "+1 deg"], float)
        elapsed = time.perf_counter() - start
        cpu = time.process_time() - start_cpu
        sizes = {stem: Path(path).stat().st_size / 1e6 for stem, path in paths.items()}
    verdict = "PASS" if elapsed <= TARGET_S else "FAIL"
    print(f"{'benchmark':<46} {'wall':>8} {'cpu':>8} {'target':>8}  result")
    print(f"{f'{EPISODES} episodes x {STEPS} steps, 3 workbooks + CSV':<46} "
          f"{elapsed:>7.2f}s {cpu:>7.2f}s {TARGET_S:>7.1f}s  {verdict}")  # fmt: skip
    for stem, size in sizes.items():
        print(f"  {stem + '.xlsx':<44} {size:>7.2f}MB")
    return 0 if verdict == "PASS" else 1


if __name__ == "__main__":
    raise SystemExit(main())
