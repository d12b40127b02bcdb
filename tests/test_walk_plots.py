"""The four PNG plots of a simulated run."""

from __future__ import annotations

from pathlib import Path

from zmpq.biped import Biped
from zmpq.plants.disturbances import Push
from zmpq.plots.walk import plot_walk
from zmpq.simulation import simulate
from zmpq.walk_plan import WalkPlan

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def test_plots_are_written_as_png(talos: Biped, tmp_path: Path) -> None:
    q = talos.reference_configuration()
    feet = talos.foot_placements(q)
    plan = WalkPlan.standing(
        talos.com(q), feet["left"].translation, feet["right"].translation, 0.3, 0.001
    )
    result = simulate(talos, plan, pushes=[Push(50.0, "y", 0.05, 0.1)], progress=False)
    paths = plot_walk(result.log, plan, talos.sole_length, talos.sole_width, tmp_path / "plots")
    assert set(paths) == {"zmp", "top_view", "margin", "qp_time"}
    for path in paths.values():
        assert path.read_bytes()[:8] == PNG_SIGNATURE
        assert path.stat().st_size > 5000
    assert not list((tmp_path / "plots").glob(".*"))  # no temporary file left
