"""``zmpq learn``: a tiny run writes the three workbooks, the CSV files and the plots."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from zmpq.biped import Biped
from zmpq.cli import build_parser, main
from zmpq.cli.learn import config_from_args

TINY = ["--episodes", "2", "--duration", "3", "--quiet", "--processes", "1"]
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def learn_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("learn")
    assert (
        main(["learn", "--scenario", "payload-shift", "--seeds", "1", "--out", str(out), *TINY])
        == 0
    )
    return out


def test_intermediate_workbook_has_a_sheet_per_episode_and_a_group_per_module(
    learn_dir: Path, talos: Biped
) -> None:
    sheets = pd.read_excel(
        learn_dir / "seed_0" / "intermediate.xlsx", sheet_name=None, header=[0, 1]
    )
    assert list(sheets) == ["episode 1", "episode 2"]
    groups = set(sheets["episode 1"].columns.get_level_values(0))
    assert set(talos.module_names) <= groups
    assert ("left_ankle_pitch", "offset_deg") in sheets["episode 2"].columns
    acted = [bool(sheets["episode 2"][(name, "acted")].iloc[0]) for name in talos.module_names]
    assert sum(acted) == 3  # one pitch, one roll and one yaw module per decision
    assert len(sheets["episode 1"]) == 1  # 3 s episode: ramp, observation, one decision


def test_final_and_iterations_workbooks(learn_dir: Path) -> None:
    final = pd.read_excel(learn_dir / "seed_0" / "final.xlsx", sheet_name=None)
    assert list(final)[:2] == ["summary", "Q episode 1"]
    summary = final["summary"]
    assert summary["changed"].tolist() == [False, True]
    assert {"mean_reward", "mean_gap_m", "min_margin_m", "epsilon"} <= set(summary.columns)
    iterations = pd.read_excel(learn_dir / "seed_0" / "iterations.xlsx")
    assert iterations["decisions"].tolist() == [1, 1]
    assert (learn_dir / "seed_0" / "intermediate" / "episode 2.csv").is_file()
    assert len(pd.read_csv(learn_dir / "episodes.csv")) == 2


@pytest.mark.parametrize("plot", ["reward", "zmp", "epsilon", "offsets"])
def test_plots_are_png(learn_dir: Path, plot: str) -> None:
    assert (learn_dir / f"{plot}.png").read_bytes()[:8] == PNG_MAGIC


def test_evaluate_writes_the_table_and_the_plot(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = [
        "learn",
        "--evaluate",
        "--scenario",
        "floor-tilt",
        "--seeds",
        "2",
        "--out",
        str(tmp_path),
    ]
    assert main([*args, *TINY]) == 0
    table = pd.read_csv(tmp_path / "evaluation.csv")
    assert set(table["method"]) == {"fixed", "plain", "forgetting"}
    assert (tmp_path / "evaluation.png").read_bytes()[:8] == PNG_MAGIC
    assert "gap_after_mm" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--scenario", "earthquake"], "unknown scenario 'earthquake'; known: floor-tilt"),
        (["--payload", "ten:0,0"], "--payload"),
        (["--method", "random"], "unknown method 'random'"),
        (["--seeds", "0"], "--seeds"),
        (["--acting", "everyone"], "unknown acting 'everyone'; known: all, one, one-per-axis"),
        (["--action-deg", "0"], "--action-deg"),
    ],
)
def test_bad_arguments_exit_2_with_a_message(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], extra: list[str], message: str
) -> None:
    assert main(["learn", "--out", str(tmp_path), *TINY, *extra]) == 2
    assert message in capsys.readouterr().err


def test_default_config_steps_one_degree_in_turns_and_action_deg_scales_the_grid() -> None:
    parser = build_parser()
    default = config_from_args(parser.parse_args(["learn"])).modules
    assert default.actions_deg == (-1.0, 0.0, 1.0) and default.acting == "one-per-axis"
    quarter = config_from_args(
        parser.parse_args(["learn", "--action-deg", "0.25", "--acting", "all"])
    ).modules
    assert quarter.actions_deg == (-0.25, 0.0, 0.25) and quarter.offset_step_deg == 0.25
    assert quarter.acting == "all"
    assert quarter.offset_edges_deg == pytest.approx(
        [0.25 * edge for edge in default.offset_edges_deg]
    )
