"""Ankle-strategy impulse bound against a hand computation."""

from __future__ import annotations

import math

import pytest

from zmpq.balance import ankle_impulse_bound
from zmpq.biped import Biped
from zmpq.zmp import GRAVITY


def test_lateral_bound_by_hand(talos: Biped) -> None:
    q = talos.reference_configuration()
    com = talos.com(q)
    left = talos.sole_placement(q, "left").translation
    # Soles are (almost) axis-aligned: the left edge is the left sole's y + half width.
    distance = left[1] + talos.sole_width / 2 - com[1]  # [m]
    expected = talos.mass * math.sqrt(GRAVITY / com[2]) * distance
    assert ankle_impulse_bound(talos, [0.0, 1.0]) == pytest.approx(expected, rel=2e-3)


def test_forward_bound_by_hand(talos: Biped) -> None:
    q = talos.reference_configuration()
    com = talos.com(q)
    distance = talos.sole_length / 2 - com[0]  # soles centred on x = 0
    expected = talos.mass * math.sqrt(GRAVITY / com[2]) * distance
    assert ankle_impulse_bound(talos, [2.0, 0.0]) == pytest.approx(expected, rel=2e-3)
