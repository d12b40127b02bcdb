"""The stabilizer in MuJoCo: walking, pushes, and agreement with the analytic plant."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from zmpq.balance import ankle_impulse_bound
from zmpq.biped import Biped
from zmpq.pattern import plan_walk
from zmpq.plants.disturbances import Push
from zmpq.plants.mujoco_plant import MujocoPlant
from zmpq.plants.pinocchio_plant import PinocchioPlant
from zmpq.simulation import SimulationResult, simulate
from zmpq.walk_plan import WalkPlan

SETTLING = 0.05  # [s] MuJoCo's soft contacts load up from zero force at start


def standing_plan(biped: Biped, duration: float) -> WalkPlan:
    q = biped.reference_configuration()
    feet = biped.foot_placements(q)
    return WalkPlan.standing(
        biped.com(q), feet["left"].translation, feet["right"].translation, duration, dt=0.001
    )


@pytest.fixture(scope="module")
def mujoco_walk(talos: Biped) -> SimulationResult:
    plan = plan_walk(talos, steps=10, step_length=0.15, dt=0.001)
    return simulate(talos, plan, plant=MujocoPlant(talos), progress=False)


def test_talos_walks_ten_steps_in_mujoco(mujoco_walk: SimulationResult) -> None:
    summary, log = mujoco_walk.summary, mujoco_walk.log
    assert not summary["fell"], summary["fall_reason"]
    assert summary["distance_walked_m"] > 1.2  # [m] ten 0.15 m steps
    measured = log["margin_measured_m"].to_numpy()
    assert np.isfinite(measured).all()
    assert measured.min() >= 0.0  # measured ZMP inside the support polygon at every tick


@pytest.mark.parametrize("direction", ["x", "y"], ids=["forward", "lateral"])
def test_standing_survives_half_the_ankle_bound(talos: Biped, direction: str) -> None:
    unit = {"x": (1.0, 0.0), "y": (0.0, 1.0)}[direction]
    duration = 0.1  # [s]
    impulse = 0.5 * ankle_impulse_bound(talos, unit)  # [N s]
    push = Push(force=impulse / duration, direction=direction, start=0.3, duration=duration)
    plant = MujocoPlant(talos, pushes=[push])
    result = simulate(talos, standing_plan(talos, 2.0), plant=plant, progress=False)
    assert not result.summary["fell"], result.summary["fall_reason"]


def test_plants_agree_on_a_pushed_standing_trial(talos: Biped) -> None:
    """CoM within 1 mm and measured ZMP within 2 mm between the two engines."""
    plan = standing_plan(talos, 1.2)
    push = [Push(force=150.0, direction=(1.0, 1.0, 0.0), start=0.3, duration=0.1)]
    logs: list[pd.DataFrame] = [
        simulate(talos, plan, plant=plant, progress=False).log
        for plant in (PinocchioPlant(talos, pushes=push), MujocoPlant(talos, pushes=push))
    ]
    analytic, mujoco = (log[log["time_s"] >= SETTLING] for log in logs)
    com_columns = ["com_x_m", "com_y_m", "com_z_m"]
    com_gap = np.abs(analytic[com_columns].to_numpy() - mujoco[com_columns].to_numpy())
    assert com_gap.max() < 1e-3
    assert np.ptp(analytic["com_x_m"]) > 5e-3  # the push moved the CoM: not a trivial match
    zmp_columns = ["zmp_measured_x_m", "zmp_measured_y_m"]
    zmp_gap = np.linalg.norm(
        analytic[zmp_columns].to_numpy() - mujoco[zmp_columns].to_numpy(), axis=1
    )
    assert zmp_gap.max() < 2e-3
