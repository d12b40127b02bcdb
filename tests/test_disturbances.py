"""Pushes and payloads: their windows, vectors and validation."""

from __future__ import annotations

import numpy as np
import pytest

from zmpq.exceptions import InvalidInputError, InvalidParameterError
from zmpq.plants.disturbances import Payload, Push


def test_push_window_is_half_open() -> None:
    push = Push(10.0, "x", start=1.0, duration=0.1)
    assert not push.active(0.999) and push.active(1.0) and push.active(1.0999)
    assert not push.active(1.1)


def test_push_force_is_its_magnitude_along_the_unit_direction() -> None:
    push = Push(-30.0, (3.0, 4.0, 0.0), duration=0.2)
    np.testing.assert_allclose(push.force_in_world, [-18.0, -24.0, 0.0])
    assert push.impulse == pytest.approx(6.0)
    np.testing.assert_allclose(Push(5.0, "y").force_in_world, [0.0, 5.0, 0.0])


def test_disturbances_reject_bad_values() -> None:
    with pytest.raises(InvalidParameterError, match="`direction` must be one of"):
        Push(10.0, direction="w")
    with pytest.raises(InvalidParameterError, match="a non-zero vector"):
        Push(10.0, direction=(0.0, 0.0, 0.0))
    with pytest.raises(InvalidParameterError, match="`duration` must be a finite number > 0"):
        Push(10.0, duration=0.0)
    with pytest.raises(InvalidParameterError, match="`mass` must be a finite number > 0"):
        Payload(-1.0)
    with pytest.raises(InvalidInputError, match="offset_in_trunk"):
        Payload(1.0, (0.0, 0.0))  # type: ignore[arg-type]
