"""Tests of zmpq.recording: workbooks read back by pandas, valid names, splits."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import openpyxl
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from zmpq.exceptions import InvalidParameterError
from zmpq.recording import (
    EXCEL_MAX_ROWS,
    FORBIDDEN_SHEET_CHARACTERS,
    WorkbookWriter,
    sheet_name,
)


def frame(rows: int, seed: int = 0) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    return pd.DataFrame(
        {
            "step": np.arange(rows),
            "reward": rng.random(rows),
            "explored": rng.random(rows) < 0.5,
            "label": [f"s{i}" for i in range(rows)],
        }
    )


def test_sheets_headers_and_values_read_back(tmp_path: Path) -> None:
    first, second = frame(30, seed=1), frame(5, seed=2)
    second.loc[2, "reward"] = np.nan
    path = tmp_path / "book.xlsx"
    with WorkbookWriter(path) as writer:
        writer.write("episode 1", first)
        writer.write("episode 2", second)
    sheets = pd.read_excel(path, sheet_name=None)
    assert list(sheets) == ["episode 1", "episode 2"]
    pd.testing.assert_frame_equal(sheets["episode 1"], first)
    pd.testing.assert_frame_equal(sheets["episode 2"], second)
    csv = pd.read_csv(tmp_path / "book" / "episode 2.csv")
    pd.testing.assert_frame_equal(csv, second)


def test_long_frames_are_split_never_truncated(tmp_path: Path) -> None:
    data = frame(25)
    path = tmp_path / "long.xlsx"
    with WorkbookWriter(path, max_rows=10) as writer:
        names = writer.write("steps", data)
    assert len(names) == 3  # 9 data rows per sheet under one header row
    sheets = pd.read_excel(path, sheet_name=None)
    assert list(sheets) == names and all(len(sheets[n]) <= 9 for n in names)
    joined = pd.concat([sheets[n] for n in names], ignore_index=True)
    pd.testing.assert_frame_equal(joined, data)
    pd.testing.assert_frame_equal(pd.read_csv(tmp_path / "long" / "steps.csv"), data)


def test_excel_limit_is_the_default() -> None:
    assert EXCEL_MAX_ROWS == 2**20
    assert WorkbookWriter("x.xlsx").max_rows == 2**20


def test_column_groups_get_one_header_row_per_level(tmp_path: Path) -> None:
    columns = pd.MultiIndex.from_product([["hip_yaw", "knee"], ["angle", "reward"]])
    data = pd.DataFrame(np.arange(12.0).reshape(3, 4) + 0.25, columns=columns)
    path = tmp_path / "modules.xlsx"
    with WorkbookWriter(path, csv=False) as writer:
        writer.write("modules", data)
    back = pd.read_excel(path, sheet_name="modules", header=[0, 1])
    pd.testing.assert_frame_equal(back, data)
    assert not (tmp_path / "modules").exists()


def test_an_interrupted_run_leaves_the_previous_files(tmp_path: Path) -> None:
    path = tmp_path / "book.xlsx"
    with WorkbookWriter(path) as writer:
        writer.write("old", frame(3))
    with pytest.raises(KeyboardInterrupt), WorkbookWriter(path) as writer:
        writer.write("new", frame(4))
        raise KeyboardInterrupt
    assert list(pd.read_excel(path, sheet_name=None)) == ["old"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["book", "book.xlsx"]
    assert [p.name for p in (tmp_path / "book").iterdir()] == ["old.csv"]


def test_names_are_cleaned_cut_and_made_unique() -> None:
    assert sheet_name("a[b]:c*d?e/f\\g") == "a_b__c_d_e_f_g"
    assert sheet_name("x" * 40) == "x" * 31
    assert sheet_name("Steps", taken=["steps"]) == "Steps~2"
    assert sheet_name("y" * 40, taken=["y" * 31]) == "y" * 29 + "~2"
    assert sheet_name("'quoted'") == "quoted"


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=60), st.lists(st.text(max_size=40), max_size=5))
def test_any_name_becomes_a_valid_new_sheet_name(name: str, taken: list[str]) -> None:
    valid = [sheet_name(t) for t in taken]
    result = sheet_name(name, valid)
    assert 1 <= len(result) <= 31
    assert not FORBIDDEN_SHEET_CHARACTERS & set(result)
    assert result.casefold() not in {t.casefold() for t in valid}
    openpyxl.Workbook().create_sheet(result)  # openpyxl's own validation


def test_bad_row_limit_is_rejected() -> None:
    with pytest.raises(InvalidParameterError, match="`max_rows` must be in"):
        WorkbookWriter("x.xlsx", max_rows=EXCEL_MAX_ROWS + 1)
