"""Closed-loop walks and pushes in the analytic plant (the library's main job)."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest

from zmpq.biped import Biped
from zmpq.pattern import plan_walk
from zmpq.plants.disturbances import Payload, Push
from zmpq.simulation import SimulationResult, format_summary, save_result, simulate
from zmpq.walk_plan import WalkPlan
from zmpq.zmp import GRAVITY

STEPS = 20
STEP_LENGTH = 0.2
DT = 0.001
PUSH_DURATION = 0.1
BOUND_FRACTION = 0.8


def walk(biped: Biped, payload: Payload | None = None) -> SimulationResult:
    plan = plan_walk(
        biped,
        steps=STEPS,
        step_length=STEP_LENGTH,
        dt=DT,
        initial_duration=0.8,
        final_duration=0.8,
    )
    return simulate(biped, plan, payload=payload, progress=False)


@pytest.fixture(scope="module")
def talos_walk(talos: Biped) -> SimulationResult:
    return walk(talos)


@pytest.fixture(scope="module")
def alexander_walk(bipeds: dict[str, Biped]) -> SimulationResult:
    return walk(bipeds["alexander"])


def assert_walked(result: SimulationResult) -> None:
    summary = result.summary
    assert not summary["fell"], format_summary(summary)
    # 20 steps of 0.2 m, the last one closing the stance: (STEPS - 1) * length
    assert summary["distance_walked_m"] == pytest.approx((STEPS - 1) * STEP_LENGTH, abs=0.03)
    assert summary["qp_failures"] == 0


@pytest.mark.parametrize("walk_fixture", ["talos_walk", "alexander_walk"])
def test_walks_twenty_steps_with_the_zmp_inside(walk_fixture: str, request) -> None:
    result: SimulationResult = request.getfixturevalue(walk_fixture)
    assert_walked(result)
    log = result.log
    assert log["qp_found"].all()
    assert (log["margin_commanded_m"] >= 0.0).all()  # every tick
    assert log["margin_measured_m"].min() >= 0.005
    assert set(log["contact"]) == {"double", "left", "right"}


def test_log_and_summary_round_trip(talos_walk: SimulationResult, tmp_path) -> None:
    paths = save_result(talos_walk, tmp_path)
    log = pd.read_csv(paths["log"])
    assert len(log) == talos_walk.summary["ticks"] == len(talos_walk.log)
    for column in ("time_s", "q_0", "com_x_m", "zmp_measured_y_m", "qp_solve_time_s"):
        np.testing.assert_allclose(log[column], talos_walk.log[column])
    summary = json.loads(paths["summary"].read_text())
    assert summary["fell"] is False and summary["qp_failures"] == 0
    assert not list(tmp_path.glob(".*.tmp"))


def test_unknown_payload_still_walks(talos: Biped) -> None:
    result = walk(talos, payload=Payload(10.0, (0.05, 0.0, 0.0)))
    assert_walked(result)


def ankle_bound(biped: Biped, direction: np.ndarray) -> float:
    r"""Impulse bound of the ankle strategy :math:`m \omega d`, in N s."""
    q = biped.reference_configuration()
    com = biped.com(q)
    polygon = biped.support_polygon(q)
    # distance from the CoM projection to the polygon edge along ``direction``
    distances = np.linspace(0.0, 0.5, 5001)
    inside = [polygon.contains(com[:2] + s * direction) for s in distances]
    d = distances[np.argmin(inside)]
    omega = math.sqrt(GRAVITY / com[2])
    return biped.mass * omega * d


@pytest.mark.parametrize(
    "direction",
    [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)],
    ids=["fwd", "back", "left", "right"],
)
def test_standing_survives_pushes_at_80_percent_of_the_ankle_bound(
    talos: Biped, direction: tuple[float, float]
) -> None:
    unit = np.array(direction)
    impulse = BOUND_FRACTION * ankle_bound(talos, unit)  # [N s]
    push = Push(impulse / PUSH_DURATION, (*direction, 0.0), start=0.3, duration=PUSH_DURATION)
    q = talos.reference_configuration()
    placements = talos.foot_placements(q)
    plan = WalkPlan.standing(
        talos.com(q), placements["left"].translation, placements["right"].translation, 2.0, DT
    )
    result = simulate(talos, plan, pushes=[push], progress=False)
    assert not result.summary["fell"], format_summary(result.summary)
    # the push really moved the robot: the CoM left its rest by several cm
    com = result.log[["com_x_m", "com_y_m"]].to_numpy()
    assert np.abs((com - com[0]) @ unit).max() > 0.01
