"""``zmpq plan``: writes the plan CSV and both plots; bad input is a clean error."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from zmpq.biped import Biped
from zmpq.cli import main
from zmpq.pattern import plan_walk

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def test_plan_writes_csv_and_plots(
    talos: Biped, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "walk"
    argv = ["plan", "--robot", "talos", "--steps", "4", "--step-length", "0.15", "--out", str(out)]
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert "talos, preview planner" in printed and "plan.csv" in printed
    frame = pd.read_csv(out / "plan.csv")
    expected = plan_walk(talos, steps=4, step_length=0.15)
    assert len(frame) == len(expected)
    np.testing.assert_allclose(frame["com_x_m"], expected.com_position[:, 0], atol=1e-8)
    np.testing.assert_allclose(frame["zmp_ref_y_m"], expected.zmp_reference[:, 1], atol=1e-8)
    assert list(frame["contact"]) == list(expected.contact)
    for name in ("zmp_com.png", "footprints.png"):
        assert (out / name).read_bytes()[:8] == PNG_SIGNATURE
    assert sorted(p.name for p in out.iterdir()) == ["footprints.png", "plan.csv", "zmp_com.png"]


def test_quiet_prints_nothing(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["plan", "--steps", "2", "--out", str(tmp_path), "--quiet", "--step-yaw", "5"]
    assert main(argv) == 0
    assert capsys.readouterr().out == ""


def test_overlapping_steps_are_a_clean_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["plan", "--steps", "3", "--step-length", "0", "--sideways", "0.12"]
    assert main([*argv, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "clear of the other foot" in err and "Traceback" not in err
    assert not any(tmp_path.iterdir())


def test_bad_period_is_a_clean_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["plan", "--dt", "0", "--out", str(tmp_path)]) == 2
    assert "`dt` must be a finite number > 0 (got 0.0)" in capsys.readouterr().err


def test_swing_and_margin_options_reach_the_plan(tmp_path: Path) -> None:
    argv = ["plan", "--steps", "2", "--apex-height", "0.08", "--zmp-margin", "0.03"]
    assert main([*argv, "--quiet", "--out", str(tmp_path)]) == 0
    frame = pd.read_csv(tmp_path / "plan.csv")
    highest = max(frame["left_foot_z_m"].max(), frame["right_foot_z_m"].max())
    assert highest == pytest.approx(0.08, abs=1e-4)
    assert main([*argv[:-1], "0.07", "--out", str(tmp_path)]) == 2
