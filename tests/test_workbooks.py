"""Tests of zmpq.learning.workbooks: the paper's three workbooks read back."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from zmpq.exceptions import InvalidParameterError
from zmpq.learning.paper import paper_env, paper_experiment
from zmpq.learning.runner import RunRecord, train_seeds
from zmpq.learning.workbooks import TRANSITION_COLUMNS, write_workbooks

LABELS = ["+0 deg", "+1 deg"]


@pytest.fixture(scope="module")
def records() -> list[RunRecord]:
    return train_seeds(paper_experiment("I", episodes=6), [0, 1, 2], progress=False)


@pytest.fixture(scope="module")
def books(records: list[RunRecord], tmp_path_factory: pytest.TempPathFactory) -> dict:
    out = tmp_path_factory.mktemp("books")
    paths = write_workbooks(records, 1, out, LABELS, paper_env("I").angle_of)
    return {stem: pd.read_excel(path, sheet_name=None) for stem, path in paths.items()}


def test_intermediate_has_one_sheet_of_transitions_per_episode(
    books: dict, records: list[RunRecord]
) -> None:
    sheets = books["intermediate"]
    assert list(sheets) == [f"episode {k}" for k in range(1, 7)] + ["all seeds"]
    steps = records[1].steps
    for k in range(6):
        written = sheets[f"episode {k + 1}"]
        expected = steps[steps["episode"] == k].reset_index(drop=True)
        expected = expected[list(TRANSITION_COLUMNS)]
        pd.testing.assert_frame_equal(written, expected, check_dtype=False)
    assert len(sheets["all seeds"]) == 6


def test_final_has_q_matrices_policies_and_totals(books: dict, records: list[RunRecord]) -> None:
    final, record = books["final"], records[1]
    q = final["q tables"]
    assert list(q.columns) == [
        "episode", "state", "state_value", "Q(+0 deg)", "Q(+1 deg)",
        "greedy_action", "greedy_label", "policy_action", "policy_label",
    ]  # fmt: skip
    np.testing.assert_array_equal(q["greedy_action"], record.q_tables.argmax(axis=2).ravel())
    np.testing.assert_array_equal(q["policy_action"], record.exploit_policies.ravel())
    last = q[q["episode"] == 5]
    # openpyxl writes 16 significant digits (Excel itself shows 15)
    np.testing.assert_allclose(
        last[["Q(+0 deg)", "Q(+1 deg)"]], record.q_tables[5], rtol=1e-15, atol=0
    )
    np.testing.assert_array_equal(last["state_value"], np.arange(11.0))
    episodes = final["episodes"]
    np.testing.assert_allclose(episodes["total_reward"], record.episodes["total_reward"])
    np.testing.assert_allclose(episodes["mean_random_value"], record.episodes["mean_random_value"])
    assert episodes["policy"].iloc[0].split(" ")[0] in {"+0", "+1"}


def test_iterations_has_iterations_durations_and_seed_statistics(
    books: dict, records: list[RunRecord]
) -> None:
    iterations = books["iterations"]
    assert list(iterations) == ["iterations", "seeds", "statistics"]
    np.testing.assert_array_equal(
        iterations["iterations"]["iterations"], records[1].episodes["steps"]
    )
    np.testing.assert_allclose(
        iterations["iterations"]["duration_s"], records[1].episodes["steps"] * 0.01
    )
    assert list(iterations["seeds"]["seed"]) == [0, 1, 2]


def test_unknown_chosen_seed_is_rejected(records: list[RunRecord], tmp_path: Path) -> None:
    with pytest.raises(InvalidParameterError, match=r"`seed` must be one of \[0, 1, 2\]"):
        write_workbooks(records, 7, tmp_path, LABELS)
