"""Confidence intervals for results over seeds."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike
from scipy import stats

from zmpq.validation import in_range


class Interval(NamedTuple):
    """An estimate with its confidence interval.

    Fields: ``estimate`` (sample mean or proportion), ``low`` and ``high`` (the
    bounds) and ``samples`` (number of samples).
    """

    estimate: float
    low: float
    high: float
    samples: int


def mean_interval(values: ArrayLike, level: float = 0.95) -> Interval:
    """Mean with Student's t confidence interval; NaN entries are ignored.

    .. math:: \\bar x \\pm t_{(1+c)/2,\\,n-1} \\, s / \\sqrt{n}
    """
    level = in_range("level", level, 0.0, 1.0, closed_low=False)
    data = np.asarray(values, dtype=np.float64)
    data = data[~np.isnan(data)]
    if data.size == 0:
        return Interval(math.nan, math.nan, math.nan, 0)
    mean = float(data.mean())
    if data.size == 1 or np.all(data == data[0]):
        return Interval(mean, mean, mean, int(data.size))
    half = stats.t.ppf((1 + level) / 2, data.size - 1) * data.std(ddof=1) / math.sqrt(data.size)
    return Interval(mean, mean - half, mean + half, int(data.size))


def proportion_interval(successes: int, count: int, level: float = 0.95) -> Interval:
    """Proportion with Wilson's score interval (sound at 0 and 1).

    .. math::
        \\frac{\\hat p + z^2/2n \\pm z \\sqrt{\\hat p(1-\\hat p)/n + z^2/4n^2}}
        {1 + z^2/n}
    """
    level = in_range("level", level, 0.0, 1.0, closed_low=False)
    if count == 0:
        return Interval(math.nan, math.nan, math.nan, 0)
    z = float(stats.norm.ppf((1 + level) / 2))
    p = successes / count
    centre = (p + z**2 / (2 * count)) / (1 + z**2 / count)
    half = z * math.sqrt(p * (1 - p) / count + z**2 / (4 * count**2)) / (1 + z**2 / count)
    # Rounding can put p a hair outside [centre - half, centre + half] at 0 or 1.
    low, high = min(p, max(0.0, centre - half)), max(p, min(1.0, centre + half))
    return Interval(p, low, high, count)
