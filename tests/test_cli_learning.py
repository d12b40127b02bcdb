"""Tests of the ``zmpq paper`` and ``zmpq compare`` commands."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from zmpq.cli import main


def test_paper_writes_workbooks_csvs_and_plots(tmp_path: Path, capsys) -> None:
    argv = ["paper", "--case", "II", "--episodes", "4", "--seeds", "3", "--seed", "2"]
    code = main([*argv, "--out", str(tmp_path), "--quiet", "--processes", "2"])
    assert code == 0
    for stem in ("intermediate", "final", "iterations"):
        assert (tmp_path / f"{stem}.xlsx").is_file() and (tmp_path / stem).is_dir()
    assert (tmp_path / "episodes.png").is_file() and (tmp_path / "seeds.png").is_file()
    seeds = pd.read_excel(tmp_path / "iterations.xlsx", sheet_name="seeds")
    assert list(seeds["seed"]) == [0, 1, 2]
    assert "case II" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--seeds", "2", "--seed", "5"], "`seed` must be in [0, 1]"),
        (["--seeds", "0"], "`seeds`"),
    ],
)
def test_paper_rejects_bad_seeds(tmp_path: Path, capsys, extra: list, message: str) -> None:
    code = main(["paper", "--case", "I", "--out", str(tmp_path), "--quiet", *extra])
    assert code == 2
    assert message in capsys.readouterr().err


def test_compare_writes_the_table_and_the_plot(tmp_path: Path, capsys) -> None:
    argv = ["compare", "--env", "shifting-goal", "--seeds", "3", "--out", str(tmp_path)]
    assert main([*argv, "--quiet"]) == 0
    table = pd.read_csv(tmp_path / "shifting-goal-table.csv")
    assert set(table["metric"]) == {
        "cumulative_reward",
        "episodes_to_recover",
        "never_recovered",
    }
    assert {"Q-learning", "forgetting Q", "Dyna-Q+"} <= set(table["method"])
    assert (table["low"] <= table["estimate"]).all()
    assert (table["estimate"] <= table["high"]).all()
    assert (tmp_path / "shifting-goal.png").is_file()
    assert (tmp_path / "shifting-goal-curves.png").is_file()
    curves = pd.read_csv(tmp_path / "shifting-goal-curves.csv")
    assert (curves.groupby("method")["mean"].diff().dropna() <= 0).all()  # step cost
    assert "Dyna-Q+" in capsys.readouterr().out


def test_compare_rejects_an_unknown_environment(capsys) -> None:
    with pytest.raises(SystemExit):
        main(["compare", "--env", "maze-of-doom"])
    assert "shifting-goal" in capsys.readouterr().err


def test_paper_outputs_are_identical_for_any_process_count(tmp_path: Path) -> None:
    argv = ["paper", "--case", "I", "--episodes", "5", "--seeds", "3", "--quiet"]
    for processes in ("1", "2"):
        assert main([*argv, "--out", str(tmp_path / processes), "--processes", processes]) == 0
    for stem in ("intermediate", "final", "iterations"):
        for csv in sorted((tmp_path / "1" / stem).glob("*.csv")):
            assert csv.read_bytes() == (tmp_path / "2" / stem / csv.name).read_bytes()
