"""Tests of zmpq.learning.statistics: coverage and closed forms of the intervals."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from zmpq.exceptions import InvalidParameterError
from zmpq.learning.statistics import mean_interval, proportion_interval


def test_mean_interval_covers_the_true_mean_95_percent_of_the_time() -> None:
    rng = np.random.default_rng(0)
    trials = 4000
    covered = 0
    for _ in range(trials):
        sample = rng.normal(3.0, 2.0, size=8)
        interval = mean_interval(sample)
        covered += interval.low <= 3.0 <= interval.high
    assert abs(covered / trials - 0.95) < 3 * math.sqrt(0.95 * 0.05 / trials)


def test_mean_interval_for_two_points_is_the_t_quantile() -> None:
    interval = mean_interval([0.0, 2.0])  # mean 1, s = sqrt(2), n = 2
    half = stats.t.ppf(0.975, 1) * math.sqrt(2) / math.sqrt(2)
    assert interval.estimate == 1.0 and math.isclose(interval.high - 1.0, half)


def test_nan_values_are_ignored_and_empty_is_nan() -> None:
    assert mean_interval([1.0, np.nan, 3.0]).samples == 2
    assert math.isnan(mean_interval([np.nan]).estimate)


def test_wilson_interval_at_zero_successes_has_its_closed_form() -> None:
    z = stats.norm.ppf(0.975)
    interval = proportion_interval(0, 30)
    assert interval.low == 0.0 and math.isclose(interval.high, z**2 / (30 + z**2))


def test_wilson_interval_is_symmetric_in_successes_and_failures() -> None:
    a, b = proportion_interval(7, 30), proportion_interval(23, 30)
    assert math.isclose(a.low, 1 - b.high) and math.isclose(a.high, 1 - b.low)


def test_bad_level_is_rejected() -> None:
    with pytest.raises(InvalidParameterError, match="`level` must be in"):
        mean_interval([1.0, 2.0], level=1.5)
