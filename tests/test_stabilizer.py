"""The controller's fallback when its QP fails, and its commanded ZMP."""

from __future__ import annotations

import numpy as np
import pytest

from zmpq.biped import Biped
from zmpq.exceptions import UnknownChoiceError
from zmpq.plants.disturbances import Push
from zmpq.simulation import simulate
from zmpq.stabilizer.settings import StabilizerSettings
from zmpq.stabilizer.stabilizer import FALLBACK_STATUS, Stabilizer
from zmpq.walk_plan import WalkPlan


def standing(biped: Biped) -> WalkPlan:
    q = biped.reference_configuration()
    placements = biped.foot_placements(q)
    return WalkPlan.standing(
        biped.com(q), placements["left"].translation, placements["right"].translation, 0.01
    )


def test_failed_qp_falls_back_to_the_previous_torques(talos: Biped) -> None:
    stabilizer = Stabilizer(talos)
    q, v = talos.reference_configuration(), np.zeros(talos.nv)
    plan = standing(talos)
    good = stabilizer.step(q, v, plan, 0, ("left", "right"))
    assert good.found and stabilizer.failures == 0
    # an impossible minimum normal force makes the next QP infeasible
    stabilizer.settings = StabilizerSettings(min_normal_force=2e4)
    failed = stabilizer.step(q, v, plan, 1, ("left", "right"))
    assert not failed.found
    assert failed.status.startswith(FALLBACK_STATUS)
    np.testing.assert_array_equal(failed.tau, good.tau)
    assert stabilizer.failures == 1
    assert np.isnan(stabilizer.commanded_zmp(failed)).all()


def test_commanded_zmp_is_the_cop_of_the_corner_forces(talos: Biped) -> None:
    stabilizer = Stabilizer(talos)
    q = talos.reference_configuration()
    solution = stabilizer.step(q, np.zeros(talos.nv), standing(talos), 0, ("left", "right"))
    # static up to the small trunk-uprighting acceleration: the weight sits under the CoM
    np.testing.assert_allclose(stabilizer.commanded_zmp(solution), talos.com(q)[:2], atol=1e-3)


def test_unknown_backend_is_refused_up_front(talos: Biped) -> None:
    with pytest.raises(UnknownChoiceError, match="unknown QP solver 'nope'"):
        Stabilizer(talos, StabilizerSettings(solver="nope"))


def test_osqp_warm_started_keeps_talos_standing_through_a_push(talos: Biped) -> None:
    plan = WalkPlan.standing(
        talos.com(talos.reference_configuration()),
        *(p.translation for p in talos.foot_placements(talos.reference_configuration()).values()),
        duration=0.4,
        dt=0.001,
    )
    push = Push(100.0, "x", start=0.05, duration=0.1)
    result = simulate(talos, plan, StabilizerSettings(solver="osqp"), pushes=[push], progress=False)
    assert not result.summary["fell"]
    assert result.summary["qp_failures"] == 0
    assert result.log["qp_found"].all()


def test_a_singular_stance_falls_back_instead_of_raising(talos: Biped, monkeypatch) -> None:
    stabilizer = Stabilizer(talos)
    q, v = talos.reference_configuration(), np.zeros(talos.nv)
    good = stabilizer.step(q, v, standing(talos), 0, ("left", "right"))

    def singular(*args, **kwargs):
        raise np.linalg.LinAlgError("Singular matrix")

    monkeypatch.setattr("zmpq.stabilizer.stabilizer.build_qp", singular)
    failed = stabilizer.step(q, v, standing(talos), 1, ("left", "right"))
    assert not failed.found and stabilizer.failures == 1
    assert failed.status == f"{FALLBACK_STATUS} (singular stance: Singular matrix)"
    np.testing.assert_array_equal(failed.tau, good.tau)
    assert stabilizer.last_problem is None
