"""The ``zmpq`` command line: robot table, standing report, error handling."""

from __future__ import annotations

import subprocess
import sys

import pytest

from zmpq.cli import main
from zmpq.description import known_robots


def test_robots_table_lists_every_robot(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robots"]) == 0
    out = capsys.readouterr().out
    for name in known_robots():
        assert name in out
    assert "90.27" in out  # Talos mass, kg


def test_stand_report(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["stand", "--robot", "talos"]) == 0
    out = capsys.readouterr().out
    assert "robot talos: 90.27 kg, 12 leg joints" in out
    assert "margin left+right" in out and "inside" in out


def test_unknown_robot_is_a_clean_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["stand", "--robot", "nao"]) == 2
    err = capsys.readouterr().err
    assert "unknown robot 'nao'; known: alexander, romeo, talos" in err
    assert "Traceback" not in err


def test_console_script_runs() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "zmpq.cli", "robots"], capture_output=True, text=True, check=False
    )
    assert result.returncode == 0, result.stderr
    assert "talos" in result.stdout
