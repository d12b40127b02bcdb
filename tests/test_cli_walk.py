"""``zmpq walk``: a short walk with a push and a payload, files, bad strings."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from zmpq.cli import main
from zmpq.cli.walk import parse_payload, parse_push
from zmpq.exceptions import InvalidParameterError


def test_short_walk_writes_log_summary_and_plots(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "walk"
    argv = ["walk", "--steps", "2", "--push", "2.0:y:40:0.1", "--payload", "5:0.05,0,0.2"]
    assert main([*argv, "--out", str(out), "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "did not fall" in printed and "QP time median/p99" in printed
    summary = json.loads((out / "summary.json").read_text())
    assert summary["fell"] is False and summary["robot"] == "talos"
    assert summary["distance_walked_m"] == pytest.approx(0.2, abs=0.03)
    for name in ("log.csv", "zmp.png", "top_view.png", "margin.png", "qp_time.png"):
        assert (out / name).stat().st_size > 1000, name


def test_push_and_payload_strings_are_parsed() -> None:
    push = parse_push("4.0:y:-80:0.1")
    assert (push.start, push.direction, push.force, push.duration) == (4.0, "y", -80.0, 0.1)
    payload = parse_payload("10:0.05,0,0.2")
    assert payload.mass == 10.0 and payload.offset_in_trunk == (0.05, 0.0, 0.2)


@pytest.mark.parametrize("text", ["4.0:w:80:0.1", "4.0:y:80", "a:y:80:0.1", "4:y:80:0"])
def test_bad_push_strings_are_clear_errors(text: str) -> None:
    with pytest.raises(InvalidParameterError) as info:
        parse_push(text)
    assert "duration" in str(info.value) or repr(text) in str(info.value)


@pytest.mark.parametrize("text", ["10:0.05,0", "ten:0,0,0", "-1:0,0,0", "10"])
def test_bad_payload_strings_are_clear_errors(text: str) -> None:
    with pytest.raises(InvalidParameterError, match="MASS:X,Y,Z") as info:
        parse_payload(text)
    assert repr(text) in str(info.value)


def test_bad_push_on_the_command_line_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["walk", "--push", "soon:y:80:0.1"]) == 2
    err = capsys.readouterr().err
    assert "START:AXIS:FORCE:DURATION" in err and "Traceback" not in err


def test_unknown_solver_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["walk", "--steps", "1", "--solver", "nope", "--quiet"]) == 2
    assert "unknown QP solver 'nope'; known: " in capsys.readouterr().err
