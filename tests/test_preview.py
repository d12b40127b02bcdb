"""Kajita preview control against the LIPM closed form and control invariants."""

from __future__ import annotations

import numpy as np
import pytest

from zmpq.biped import Biped
from zmpq.exceptions import InvalidInputError, InvalidParameterError
from zmpq.preview import (
    DEFAULT_COM_HEIGHT,
    DEFAULT_HORIZON,
    DEFAULT_PERIOD,
    PreviewController,
    PreviewGains,
    cart_table_matrices,
    preview_trajectory,
    startup_window,
)
from zmpq.zmp import GRAVITY


@pytest.fixture(scope="module")
def gains() -> PreviewGains:
    return PreviewGains.compute()


def test_defaults_are_kajitas(gains: PreviewGains) -> None:
    assert (DEFAULT_PERIOD, DEFAULT_COM_HEIGHT, DEFAULT_HORIZON) == (0.005, 0.814, 1.6)
    assert gains.preview_ticks == 320
    assert gains.preview[0] == pytest.approx(-gains.integral)


def test_gains_are_frozen(gains: PreviewGains) -> None:
    with pytest.raises(AttributeError):
        gains.integral = 0.0  # type: ignore[misc]


def test_cart_table_matrices_integrate_constant_jerk_exactly() -> None:
    dt, jerk = 0.01, 2.0
    A, B, C = cart_table_matrices(dt, 0.8)
    state = np.array([0.1, 0.2, 0.3])
    for _ in range(50):
        state = A @ state + B * jerk
    t = 50 * dt
    expected = [0.1 + 0.2 * t + 0.3 * t**2 / 2 + jerk * t**3 / 6, 0.2 + 0.3 * t + jerk * t**2 / 2]
    np.testing.assert_allclose(state[:2], expected, rtol=1e-12)
    assert C @ np.array([0.0, 0.0, GRAVITY]) == pytest.approx(-0.8)


@pytest.mark.parametrize("half_period", [0.8, 1.0])
def test_lipm_square_wave_sway_amplitude(half_period: float) -> None:
    """Steady CoM sway under a square-wave ZMP is W (1 - sech(omega Ts / 2))."""
    amplitude, dt = 0.1, 0.005
    gains = PreviewGains.compute(dt=dt, com_height=DEFAULT_COM_HEIGHT)
    time = np.arange(round(30.0 / dt)) * dt
    reference = np.zeros((len(time), 2))
    reference[:, 1] = np.where(np.floor(time / half_period) % 2 == 0, amplitude, -amplitude)
    result = preview_trajectory(gains, reference, np.zeros((3, 2)))
    steady = result.com[(time > 20.0) & (time < 28.0), 0, 1]
    omega = np.sqrt(GRAVITY / DEFAULT_COM_HEIGHT)
    expected = amplitude * (1.0 - 1.0 / np.cosh(omega * half_period / 2.0))
    assert steady.max() == pytest.approx(expected, abs=1e-3)
    assert -steady.min() == pytest.approx(expected, abs=1e-3)


def test_constant_reference_has_no_steady_state_error(gains: PreviewGains) -> None:
    reference = np.tile([0.3, -0.2], (round(8.0 / gains.dt), 1))
    result = preview_trajectory(gains, reference, np.zeros((3, 2)))
    np.testing.assert_allclose(result.com[-1, 0], [0.3, -0.2], atol=1e-6)
    np.testing.assert_allclose(result.com[-1, 1:], 0.0, atol=1e-5)
    np.testing.assert_allclose(result.zmp[-1], [0.3, -0.2], atol=1e-6)


def _walk_like_reference(dt: float) -> np.ndarray:
    """Alternating lateral steps advancing 0.2 m, linear transfers of 0.2 s."""
    knots_t = [0.0, 1.6]
    knots = [[0.0, 0.0], [0.0, 0.0]]
    for step in range(8):
        side = 0.09 if step % 2 else -0.09
        knots_t += [knots_t[-1] + 0.2, knots_t[-1] + 0.8]
        knots += [[0.2 * step, side], [0.2 * step, side]]
    knots_t += [knots_t[-1] + 0.2, knots_t[-1] + 2.0]
    knots += [[1.4, 0.0], [1.4, 0.0]]
    time = np.arange(round(knots_t[-1] / dt)) * dt
    knots_array = np.array(knots)
    return np.column_stack([np.interp(time, knots_t, knots_array[:, i]) for i in range(2)])


def test_shorter_previews_track_worse() -> None:
    reference = _walk_like_reference(0.005)
    errors = []
    for horizon in (1.6, 1.4, 1.2, 1.0, 0.8, 0.6, 0.4):
        gains = PreviewGains.compute(horizon=horizon)
        result = preview_trajectory(gains, reference)
        errors.append(np.sqrt(np.mean((result.zmp - reference) ** 2)))
    assert np.all(np.diff(errors) > 0.0), errors


def test_planned_zmp_is_the_cart_table_zmp_of_the_com(gains: PreviewGains) -> None:
    result = preview_trajectory(gains, _walk_like_reference(gains.dt))
    expected = result.com[:, 0] - DEFAULT_COM_HEIGHT / GRAVITY * result.com[:, 2]
    np.testing.assert_allclose(result.zmp, expected, atol=1e-12)


def test_com_state_integrates_the_jerk(gains: PreviewGains) -> None:
    result = preview_trajectory(gains, _walk_like_reference(gains.dt))
    A, B = gains.A, gains.B
    predicted = (
        np.einsum("ij,kja->kia", A, result.com[:-1]) + B[None, :, None] * result.jerk[:-1, None]
    )
    np.testing.assert_allclose(result.com[1:], predicted, atol=1e-9)


@pytest.mark.parametrize("dt", [0.005, 0.001])
def test_streaming_controller_matches_whole_trajectory(dt: float) -> None:
    gains = PreviewGains.compute(dt=dt)
    reference = _walk_like_reference(dt)[: round(5.0 / dt)]
    whole = preview_trajectory(gains, reference)
    padded = np.vstack([reference, np.repeat(reference[-1:], gains.preview_ticks, axis=0)])
    controller = PreviewController(gains, whole.com[0])
    for tick in range(len(reference)):
        np.testing.assert_allclose(controller.state, whole.com[tick], atol=1e-9)
        jerk = controller.step(padded[tick : tick + gains.preview_ticks + 1])
        np.testing.assert_allclose(jerk, whole.jerk[tick], rtol=1e-6, atol=1e-6)


def test_one_millisecond_has_1600_preview_gains() -> None:
    gains = PreviewGains.compute(dt=0.001)
    assert gains.preview_ticks == 1600
    assert np.all(np.isfinite(gains.preview))
    assert abs(gains.preview[-1]) < 0.02 * abs(gains.preview[0])


@pytest.mark.parametrize(
    ("name", "value"),
    [("dt", 0.0), ("dt", -0.005), ("com_height", 0.0), ("horizon", -1.0), ("r", 0.0), ("qe", 0.0)],
)
def test_invalid_gain_parameters(name: str, value: float) -> None:
    with pytest.raises(InvalidParameterError, match=f"`{name}` must be a finite number > 0"):
        PreviewGains.compute(**{name: value})


def test_negative_state_weight_is_rejected() -> None:
    with pytest.raises(InvalidParameterError, match="`qx` must be a finite number >= 0"):
        PreviewGains.compute(qx=-1.0)


def test_horizon_below_one_period_is_rejected() -> None:
    with pytest.raises(InvalidParameterError, match=r"`horizon` must be >= dt"):
        PreviewGains.compute(dt=0.005, horizon=0.001)


def test_bad_reference_and_window_shapes(gains: PreviewGains) -> None:
    with pytest.raises(InvalidInputError, match="zmp_reference"):
        preview_trajectory(gains, np.zeros((10, 3)))
    with pytest.raises(InvalidInputError, match="initial_state"):
        preview_trajectory(gains, np.zeros((10, 2)), np.zeros(3))
    controller = PreviewController(gains, np.zeros((3, 2)))
    with pytest.raises(InvalidInputError, match="`zmp_preview` must have 321 rows"):
        controller.step(np.zeros((5, 2)))
    with pytest.raises(InvalidInputError, match="initial_state"):
        PreviewController(gains, np.full((3, 2), np.nan))


def test_gains_for_a_biped_use_its_com_height(talos: Biped) -> None:
    gains = PreviewGains.for_biped(talos, dt=0.01)
    q = talos.reference_configuration()
    assert gains.com_height == pytest.approx(talos.com(q)[2])  # soles at z = 0
    assert (gains.dt, gains.preview_ticks) == (0.01, 160)


@pytest.mark.parametrize("startup", [1, 100, 250])
def test_startup_preview_matches_the_streaming_controller(
    gains: PreviewGains, startup: int
) -> None:
    reference = _walk_like_reference(gains.dt)[:900]
    whole = preview_trajectory(gains, reference, startup_ticks=startup)
    horizon = gains.preview_ticks
    padded = np.vstack([reference, np.repeat(reference[-1:], horizon, axis=0)])
    controller = PreviewController(gains, whole.com[0])
    for tick in range(len(reference)):
        np.testing.assert_allclose(controller.state, whole.com[tick], atol=1e-9)
        window = startup_window(padded[tick : tick + horizon + 1], min(horizon, startup + tick))
        controller.step(window)


def test_startup_removes_the_kick_of_a_late_start(gains: PreviewGains) -> None:
    """A weight shift 0.8 s after a start at rest: the growing preview stays closer."""
    reference = _walk_like_reference(gains.dt)[round(0.8 / gains.dt) :]
    kajita = preview_trajectory(gains, reference)
    growing = preview_trajectory(gains, reference, startup_ticks=round(0.8 / gains.dt))
    standing = slice(0, round(0.8 / gains.dt))
    kick = np.abs(kajita.zmp[standing] - reference[standing]).max()
    gentle = np.abs(growing.zmp[standing] - reference[standing]).max()
    assert gentle < kick / 3
    full = round(DEFAULT_HORIZON / gains.dt)
    np.testing.assert_allclose(growing.com[full:, 0], kajita.com[full:, 0], atol=2e-3)


def test_tail_gain_is_the_rest_of_the_preview_series(gains: PreviewGains) -> None:
    """Closed-form tail = the gains a 60 s horizon adds; all gains sum to -G_x[0]."""
    long = PreviewGains.compute(horizon=60.0)
    np.testing.assert_allclose(long.preview[: gains.preview_ticks], gains.preview, atol=1e-9)
    assert gains.tail == pytest.approx(long.preview[gains.preview_ticks :].sum(), rel=1e-9)
    assert gains.window.sum() == pytest.approx(-gains.state[0], rel=1e-9)
    assert PreviewGains.compute(hold_beyond_horizon=False).tail == 0.0


def test_plan_does_not_depend_on_the_world_origin(gains: PreviewGains) -> None:
    reference = _walk_like_reference(gains.dt)
    shift = np.array([10.0, -4.0])
    here = preview_trajectory(gains, reference)
    there = preview_trajectory(gains, reference + shift)
    np.testing.assert_allclose(there.com[:, 0] - shift, here.com[:, 0], atol=1e-8)
    np.testing.assert_allclose(there.com[:, 1:], here.com[:, 1:], atol=1e-7)
    kajita = PreviewGains.compute(hold_beyond_horizon=False)
    drift = preview_trajectory(kajita, reference + shift).zmp - shift
    assert np.abs(drift - preview_trajectory(kajita, reference).zmp).max() > 0.1
