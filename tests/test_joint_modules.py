"""The joint-module layer: state, reward, ZMP-less rejection, scenarios, reproducibility."""

from __future__ import annotations

import math
from dataclasses import replace
from itertools import pairwise

import numpy as np
import pandas as pd
import pytest

from zmpq.biped import Biped
from zmpq.exceptions import InvalidParameterError, UnknownChoiceError
from zmpq.joint_modules.evaluation import confidence_interval, run_metrics
from zmpq.joint_modules.joint_module import JointModule
from zmpq.joint_modules.layer import JointModuleLayer
from zmpq.joint_modules.scenarios import Scenario
from zmpq.joint_modules.settings import MissingZmpStateError, ModuleSettings, TrialSettings
from zmpq.joint_modules.training import LearningConfig, train, train_many
from zmpq.joint_modules.trial import run_episode
from zmpq.learning.agent import AgentSettings
from zmpq.stabilizer.gait_offsets import GaitOffsets, com_shift_jacobian
from zmpq.stabilizer.stabilizer import Stabilizer
from zmpq.walk_plan import WalkPlan

SHORT = TrialSettings(duration=3.0)  # the ramp, the observation period, one decision


@pytest.fixture(scope="module")
def layer(talos: Biped) -> JointModuleLayer:
    return JointModuleLayer(talos, ModuleSettings(), seed=1)


def test_one_module_per_leg_joint_with_the_axis_of_its_joint(
    talos: Biped, layer: JointModuleLayer
) -> None:
    assert layer.names == talos.module_names
    observed = {module.name: module.zmp_axis for module in layer.modules}
    assert observed["left_ankle_pitch"] == observed["right_knee"] == "x"
    assert observed["left_hip_roll"] == observed["right_ankle_roll"] == "y"
    assert observed["left_hip_yaw"] == "distance"


def test_state_bins_the_error_on_the_module_axis() -> None:
    module = JointModule("left_ankle_pitch", "pitch", ModuleSettings(), seed=0)
    edges = ModuleSettings().zmp_edges
    errors = [edges[0] - 1e-3, *[(a + b) / 2 for a, b in pairwise(edges)], edges[-1] + 1e-3]
    states = [module.state(error) for error in errors]
    assert states == sorted(set(states)) and len(states) == module.error_bins
    zero_offset_bin = len(ModuleSettings().offset_edges_deg) // 2
    assert states[0] == zero_offset_bin * module.error_bins


def test_by_default_an_action_moves_the_offset_by_one_degree_clipped_at_two(
    talos: Biped,
) -> None:
    """The issue's default action set {-1, 0, +1} degree, as the stabilizer receives it."""
    settings = replace(ModuleSettings(), agent=AgentSettings(epsilon=1.0))  # random actions
    layer = JointModuleLayer(talos, replace(settings, acting="all"), seed=0)
    knee = talos.module_names.index("left_knee")
    seen = set()
    for _ in range(40):
        before = layer.gait_offsets().angles[knee]
        step = math.radians(settings.actions_deg[layer.act([0] * 12)[knee].action])
        limit = math.radians(2.0)
        assert layer.gait_offsets().angles[knee] == pytest.approx(
            min(max(before + step, -limit), limit), abs=1e-15
        )
        seen.add(layer.modules[knee].offset_deg)
    assert ModuleSettings().actions_deg == (-1.0, 0.0, 1.0)
    assert seen == {-2.0, -1.0, 0.0, 1.0, 2.0}


def _random_layer(talos: Biped, acting: str) -> JointModuleLayer:
    settings = ModuleSettings(acting=acting, agent=AgentSettings(epsilon=1.0))
    return JointModuleLayer(talos, settings, seed=3)


def test_in_turns_one_module_per_axis_acts_and_each_once_per_cycle(talos: Biped) -> None:
    layer = _random_layer(talos, "one-per-axis")
    axes = [module.zmp_axis for module in layer.modules]
    pitch = [i for i, axis in enumerate(axes) if axis == "x"]
    acted = np.zeros(12, dtype=int)
    for _ in range(len(pitch)):
        before = layer.offsets_deg()
        choices = layer.act([0] * 12)
        acting = [choice is not None for choice in choices]
        assert sorted(axes[i] for i in np.flatnonzero(acting)) == ["distance", "x", "y"]
        held = ~np.array(acting)
        np.testing.assert_array_equal(layer.offsets_deg()[held], before[held])
        acted += acting
    assert (acted[pitch] == 1).all()  # six pitch modules, six decisions: each acted once


def test_in_turns_a_decision_moves_the_com_by_at_most_one_joint_per_axis(talos: Biped) -> None:
    """Implied CoM shift per decision: at most one column of each axis group times 1 degree
    (the sum over the groups of their largest column); all twelve at once exceed it."""
    columns = np.abs(com_shift_jacobian(talos)[:2]) * math.radians(1.0)
    axes = np.array([module.zmp_axis for module in _random_layer(talos, "all").modules])
    bound = sum(columns[:, axes == axis].max(axis=1) for axis in ("x", "y", "distance"))
    steps = {}
    for acting in ("one-per-axis", "all"):
        layer = _random_layer(talos, acting)
        shifts = [layer.gait_offsets().com_shift_in_world[:2]]
        for _ in range(30):
            layer.act([0] * 12)
            shifts.append(layer.gait_offsets().com_shift_in_world[:2])
        steps[acting] = np.abs(np.diff(shifts, axis=0)).max(axis=0)
    assert (steps["one-per-axis"] <= bound + 1e-12).all()
    assert steps["all"][0] > 2 * bound[0]


def test_only_the_modules_that_acted_learn(talos: Biped) -> None:
    layer = _random_layer(talos, "one")
    tables = [module.agent.q_table.copy() for module in layer.modules]
    choices = layer.act([0] * 12)
    layer.learn([0] * 12, choices, [0.5] * 12, [1] * 12, False)
    changed = [
        not np.array_equal(module.agent.q_table, table)
        for module, table in zip(layer.modules, tables, strict=True)
    ]
    assert changed == [choice is not None for choice in choices] and sum(changed) == 1


def test_reward_is_exp_of_minus_alpha_times_the_distance(talos: Biped) -> None:
    centre, zmp = np.array([0.0, 0.0]), np.array([0.006, -0.008])
    alpha = 50.0
    distance = ModuleSettings(reward_alpha=alpha, reward_gap="distance")
    shared = JointModuleLayer(talos, distance, seed=0)
    assert shared.rewards(zmp, centre, False) == pytest.approx([math.exp(-alpha * 0.01)] * 12)
    own = JointModuleLayer(talos, ModuleSettings(reward_alpha=alpha), seed=0)  # the default
    rewards = dict(zip(own.names, own.rewards(zmp, centre, False), strict=True))
    assert rewards["left_knee"] == pytest.approx(math.exp(-alpha * 0.006))
    assert rewards["left_ankle_roll"] == pytest.approx(math.exp(-alpha * 0.008))
    assert rewards["left_hip_yaw"] == pytest.approx(math.exp(-alpha * 0.01))
    assert shared.rewards(zmp, centre, True) == [0.0] * 12


def test_a_module_that_never_sees_the_zmp_is_rejected(talos: Biped) -> None:
    blind = ModuleSettings(module_axes={"left_knee": "none"})
    with pytest.raises(MissingZmpStateError, match="'left_knee'.*cannot balance") as info:
        JointModuleLayer(talos, blind, seed=0)
    assert info.value.module == "left_knee"
    with pytest.warns(UserWarning, match="left_knee"):
        JointModuleLayer(talos, replace(blind, allow_blind=True), seed=0)


def test_bad_module_settings_name_the_value_and_the_choices() -> None:
    with pytest.raises(UnknownChoiceError, match="'sideways'.*distance"):
        ModuleSettings(axes={"pitch": "sideways"})
    with pytest.raises(UnknownChoiceError, match="'sarsa'.*forgetting"):
        ModuleSettings(learner="sarsa")
    with pytest.raises(UnknownChoiceError, match="'everyone'.*one-per-axis"):
        ModuleSettings(acting="everyone")
    with pytest.raises(InvalidParameterError, match="actions_deg"):
        ModuleSettings(actions_deg=(-0.3, 0.0, 0.3), offset_step_deg=0.25)
    with pytest.raises(InvalidParameterError, match="zmp_edges"):
        ModuleSettings(zmp_edges=(0.01, -0.01))
    with pytest.raises(InvalidParameterError, match="settle_time"):
        TrialSettings(decision_period=0.5, settle_time=0.6)
    with pytest.raises(InvalidParameterError, match="ramp_time"):
        TrialSettings(ramp_time=-1.0)
    with pytest.raises(InvalidParameterError, match="decision_period.*after the ramp"):
        TrialSettings(duration=2.0, ramp_time=1.0)


def _ankles_back(talos: Biped) -> JointModuleLayer:
    layer = JointModuleLayer(talos, ModuleSettings(agent=AgentSettings(epsilon=0.0)), seed=0)
    for module in layer.modules:
        if module.name.endswith("ankle_pitch"):
            module.offset_index = 1  # +1 degree: leans back, against the payload in front
    return layer


def test_carried_over_offsets_blend_in_monotonically_over_the_ramp(
    talos: Biped, monkeypatch: pytest.MonkeyPatch
) -> None:
    layer = _ankles_back(talos)
    target = layer.gait_offsets()
    sent: list[tuple[np.ndarray, np.ndarray]] = []
    original = Stabilizer.set_gait_offsets

    def record(self: Stabilizer, offsets: GaitOffsets) -> None:
        sent.append((offsets.angles.copy(), offsets.com_shift_in_world.copy()))
        original(self, offsets)

    monkeypatch.setattr(Stabilizer, "set_gait_offsets", record)
    settings = TrialSettings(duration=3.0, ramp_time=0.5)
    run_episode(talos, layer, Scenario("payload-shift", 0), 0, settings, 100.0)
    ramp = sent[: settings.ramp_ticks]
    angles = np.array([angle for angle, _ in ramp])
    knee = talos.module_names.index("left_knee")
    ankle = talos.module_names.index("left_ankle_pitch")
    assert (np.diff(angles[:, ankle]) > 0).all() and angles[0, ankle] < 0.05 * target.angles[ankle]
    np.testing.assert_array_equal(angles[-1], target.angles)
    assert (angles[:, knee] == 0).all()
    for angle, shift in ramp:  # the CoM shift stays the one the angles imply
        np.testing.assert_allclose(
            shift, angle[ankle] / target.angles[ankle] * target.com_shift_in_world, atol=1e-15
        )


def test_the_ramp_keeps_the_start_up_swing_of_the_zmp_smaller(talos: Biped) -> None:
    """A CoM target step first sends the ZMP the wrong way; a smooth ramp sends it less far."""
    margins = []
    for ramp_time in (0.0, 1.0):
        settings = TrialSettings(duration=3.0, ramp_time=ramp_time)
        result = run_episode(
            talos, _ankles_back(talos), Scenario("payload-shift", 0), 0, settings, 100.0
        )
        margins.append(result.summary["min_margin_m"])
    assert margins[1] > margins[0] + 0.002


def test_scenario_validation_errors() -> None:
    with pytest.raises(
        UnknownChoiceError, match="'earthquake'.*floor-tilt, payload-shift, periodic-pushes"
    ):
        Scenario("earthquake", 3)
    with pytest.raises(InvalidParameterError, match="change_episode"):
        Scenario("floor-tilt", -1)
    with pytest.raises(InvalidParameterError, match="episodes"):
        Scenario.named("floor-tilt", 1)
    with pytest.raises(InvalidParameterError, match="change_episode.*less than"):
        LearningConfig("talos", Scenario("floor-tilt", 5), episodes=5)
    with pytest.raises(UnknownChoiceError, match="'random'.*fixed"):
        LearningConfig("talos", Scenario("floor-tilt", 1), episodes=5, method="random")


def test_floor_tilt_puts_the_static_zmp_behind_the_com_by_height_times_tan(talos: Biped) -> None:
    """At rest under gravity g (-sin b, 0, -cos b) the ZMP is c_x - z_c tan b (floor frame)."""
    plant = Scenario("floor-tilt", change_episode=0, tilt_deg=2.0).plant(talos, 0, 3.0)
    stabilizer = Stabilizer(talos)
    q = talos.reference_configuration()
    feet = talos.foot_placements(q)
    plan = WalkPlan.standing(
        talos.com(q), feet["left"].translation, feet["right"].translation, 3.0, 0.02
    )
    for tick in range(len(plan)):
        solution = stabilizer.step(plant.q, plant.v, plan, tick, plant.contacts)
        plant.step(solution.tau, plan.dt)
    com = talos.com(plant.q)
    expected = com[0] - com[2] * math.tan(math.radians(2.0))
    assert plant.fall() is None
    assert plant.measured_zmp()[0] == pytest.approx(expected, abs=5e-4)
    assert plant.measured_zmp()[0] < -0.02  # the robot does not know the floor tilted


def test_periodic_pushes_cover_the_episode() -> None:
    pushes = Scenario("periodic-pushes", 0, push_period=1.0, push_duration=0.5).pushes(3.0)
    assert [push.start for push in pushes] == [0.5, 1.5, 2.5]
    assert all(push.force_in_world[0] > 0 for push in pushes)


def test_payload_appears_at_the_change_episode(talos: Biped) -> None:
    scenario = Scenario("payload-shift", change_episode=2)
    masses = [scenario.plant(talos, episode, 1.0).mass for episode in (1, 2)]
    assert masses[1] - masses[0] == pytest.approx(scenario.payload_after.mass)


def _tiny_config(method: str = "forgetting") -> LearningConfig:
    return LearningConfig(
        "talos", Scenario("payload-shift", 1), episodes=2, method=method, trial=SHORT
    )


def _without_wall_time(frame: pd.DataFrame) -> pd.DataFrame:
    return frame.drop(columns=["wall_time_s"])


def test_same_seed_same_run_bit_for_bit() -> None:
    first, second = train(_tiny_config(), seed=7), train(_tiny_config(), seed=7)
    pd.testing.assert_frame_equal(
        _without_wall_time(first.episodes), _without_wall_time(second.episodes)
    )
    for a, b in zip(first.transitions, second.transitions, strict=True):
        pd.testing.assert_frame_equal(a, b)
    other = train(_tiny_config(), seed=8)
    assert not other.transitions[1].equals(first.transitions[1])


def test_results_do_not_depend_on_the_process_count() -> None:
    jobs = [(_tiny_config(), 0), (_tiny_config("plain"), 1)]
    serial, parallel = train_many(jobs, 1, False), train_many(jobs, 2, False)
    for a, b in zip(serial, parallel, strict=True):
        pd.testing.assert_frame_equal(
            _without_wall_time(a.episodes), _without_wall_time(b.episodes)
        )


def test_run_metrics_on_a_hand_made_run() -> None:
    gaps = [0.004] * 4 + [0.012, 0.010, 0.007, 0.004, 0.004, 0.004]
    episodes = pd.DataFrame(
        {"mean_gap_m": gaps, "min_margin_m": np.linspace(0.09, 0.08, 10), "fell": [False] * 10}
    )
    metrics = run_metrics(episodes, change_episode=4, window=2, tolerance=0.001)
    assert metrics["gap_before_mm"] == pytest.approx(4.0)
    assert metrics["gap_after_mm"] == pytest.approx(4.0)
    assert metrics["recovery_episodes"] == 3 and metrics["recovered"] == 1.0
    assert metrics["margin_after_mm"] == pytest.approx(80.0)


def test_confidence_interval_matches_the_t_quantile() -> None:
    values = np.array([1.0, 2.0, 3.0, 4.0])
    mean, low, high = confidence_interval(values)
    half = 3.182446305284263 * np.std(values, ddof=1) / 2.0  # t(0.975, 3)
    assert (mean, low, high) == pytest.approx((2.5, 2.5 - half, 2.5 + half))
