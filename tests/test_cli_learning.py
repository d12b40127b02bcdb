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
def test_paper_rejects_bad_seeds(
    tmp_path: Path, capsys, extra: list, message: str
) -> None:
    code = main(["paper", "--case", "I", "--out", str(tmp_path), "--quiet", *extra])
    assert code == 2
    assert message in capsys.readouterr().err
