"""Excel workbooks (and the same data as CSV) that are never left half-written.

:class:`WorkbookWriter` holds one open openpyxl workbook per file. Each call
to :meth:`WorkbookWriter.write` adds a pandas DataFrame as a sheet with its
header row(s) (one per column level, so a group of columns per joint module is
a two-level header). Sheet names are made valid for Excel (at most 31
characters, none of ``[]:*?/\\``, unique regardless of case); a frame with more
rows than fit in one sheet (1,048,576 rows including the header) is split over
several sheets, never truncated. Everything is written under temporary names
and renamed into place when the writer closes without error, so an interrupted
run leaves either the previous files or the complete new ones.

The CSV copy holds one file per frame, ``<workbook stem>/<sheet name>.csv``,
unsplit. Floats keep 16 significant digits in the workbook (openpyxl's
format; Excel itself shows 15) and every digit in the CSV.
"""

from __future__ import annotations

import math
import os
import shutil
from collections.abc import Collection
from pathlib import Path
from types import TracebackType
from typing import Any

import pandas as pd
from openpyxl import Workbook

from zmpq.exceptions import InvalidParameterError

EXCEL_MAX_ROWS = 1_048_576
"""Rows of an Excel sheet, header included."""

EXCEL_MAX_SHEET_NAME = 31
"""Characters of an Excel sheet name."""

FORBIDDEN_SHEET_CHARACTERS = frozenset("[]:*?/\\")
"""Characters Excel refuses in sheet names."""


def sheet_name(name: str, taken: Collection[str] = ()) -> str:
    """A valid Excel sheet name close to ``name`` and not in ``taken``.

    Forbidden characters become ``_``, leading and trailing apostrophes are
    dropped, the name is cut to 31 characters and, if it clashes (ignoring
    case) with a taken name, ends with ``~2``, ``~3``...
    """
    cleaned = "".join("_" if c in FORBIDDEN_SHEET_CHARACTERS else c for c in str(name))
    cleaned = cleaned.strip("'").strip() or "sheet"
    used = {t.casefold() for t in taken}
    candidate, number = cleaned[:EXCEL_MAX_SHEET_NAME], 1
    while candidate.casefold() in used:
        number += 1
        suffix = f"~{number}"
        candidate = cleaned[: EXCEL_MAX_SHEET_NAME - len(suffix)] + suffix
    return candidate


def _header_rows(frame: pd.DataFrame) -> list[list[str]]:
    if isinstance(frame.columns, pd.MultiIndex):
        levels = frame.columns.nlevels
        return [[str(col[level]) for col in frame.columns] for level in range(levels)]
    return [[str(col) for col in frame.columns]]


def _cell(value: Any) -> Any:
    if isinstance(value, float) and math.isnan(value):
        return None
    return value


class WorkbookWriter:
    """Write DataFrames as sheets of one workbook and as CSV files, atomically.

    Use as a context manager; the files appear when it exits without error.

    Args:
        path: The ``.xlsx`` file to write.
        csv: Also write each frame as CSV under ``path`` without its suffix.
        max_rows: Rows per sheet, header included (Excel's limit by default;
            smaller values are for tests).
    """

    def __init__(
        self, path: str | Path, *, csv: bool = True, max_rows: int = EXCEL_MAX_ROWS
    ) -> None:
        if not 2 <= max_rows <= EXCEL_MAX_ROWS:
            raise InvalidParameterError("max_rows", max_rows, f"in [2, {EXCEL_MAX_ROWS}]")
        self.path = Path(path)
        self.csv_dir = self.path.with_suffix("") if csv else None
        self.max_rows = max_rows
        self.sheet_names: list[str] = []
        self._book = Workbook(write_only=True)
        self._tmp = self.path.with_name(f".{self.path.name}.{os.getpid()}.tmp")
        self._tmp_csv = self.path.with_name(f".{self.path.stem}.{os.getpid()}.csv.tmp")
        self._closed = False

    def __enter__(self) -> WorkbookWriter:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if self.csv_dir is not None:
            shutil.rmtree(self._tmp_csv, ignore_errors=True)
            self._tmp_csv.mkdir()
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        if kind is None:
            self.close()
        else:
            self.discard()

    def write(self, name: str, frame: pd.DataFrame) -> list[str]:
        """Add ``frame`` as one sheet (or several if it is too long).

        Args:
            name: Wanted sheet name; made valid and unique.
            frame: The data; its columns (one or more levels) form the header.

        Returns:
            The names of the sheets written, in order.
        """
        header = _header_rows(frame)
        per_sheet = self.max_rows - len(header)
        base = sheet_name(name, self.sheet_names)
        values = frame.astype(object).to_numpy()
        written = []
        for part, start in enumerate(range(0, max(len(frame), 1), per_sheet), start=1):
            title = base if part == 1 else sheet_name(f"{base} p{part}", self.sheet_names)
            sheet = self._book.create_sheet(title)
            for row in header:
                sheet.append(row)
            for row in values[start : start + per_sheet]:
                sheet.append([_cell(v) for v in row])
            self.sheet_names.append(title)
            written.append(title)
        if self.csv_dir is not None:
            frame.to_csv(self._tmp_csv / f"{base}.csv", index=False)
        return written

    def close(self) -> None:
        """Save under the temporary names, then rename into place."""
        if self._closed:
            return
        self._closed = True
        if not self.sheet_names:
            self._book.create_sheet("empty")
        self._book.save(self._tmp)
        os.replace(self._tmp, self.path)
        if self.csv_dir is not None:
            shutil.rmtree(self.csv_dir, ignore_errors=True)
            os.replace(self._tmp_csv, self.csv_dir)

    def discard(self) -> None:
        """Drop everything written so far; existing files are left untouched."""
        self._closed = True
        self._tmp.unlink(missing_ok=True)
        shutil.rmtree(self._tmp_csv, ignore_errors=True)
