"""Input checks shared by the public API: shapes, finiteness, ranges."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from zmpq.exceptions import InvalidInputError, InvalidParameterError


def vector(name: str, value: ArrayLike, size: int) -> NDArray[np.float64]:
    """Return ``value`` as a finite float vector of length ``size``.

    Raises:
        InvalidInputError: Wrong shape, or NaN or infinite entries.
    """
    array = np.asarray(value, dtype=np.float64)
    if array.shape != (size,):
        raise InvalidInputError(name, value, f"must have shape ({size},)")
    if not math.isfinite(array.sum()):
        raise InvalidInputError(name, value, "must hold only finite numbers")
    return array


def matrix(name: str, value: ArrayLike, columns: int) -> NDArray[np.float64]:
    """Return ``value`` as a finite float array of shape ``(n, columns)``.

    Raises:
        InvalidInputError: Wrong shape, or NaN or infinite entries.
    """
    array = np.asarray(value, dtype=np.float64)
    if array.ndim == 1 and array.shape == (columns,):
        array = array[np.newaxis, :]
    if array.ndim != 2 or array.shape[1] != columns:
        raise InvalidInputError(name, value, f"must have shape (n, {columns})")
    if not np.isfinite(array).all():
        raise InvalidInputError(name, value, "must hold only finite numbers")
    return array


def positive(name: str, value: float) -> float:
    """Return ``value`` as a float if it is finite and strictly positive.

    Raises:
        InvalidParameterError: Otherwise.
    """
    number = float(value)
    if not (math.isfinite(number) and number > 0.0):
        raise InvalidParameterError(name, value, "a finite number > 0")
    return number


def finite(name: str, value: float) -> float:
    """Return ``value`` as a float if it is finite.

    Raises:
        InvalidParameterError: Otherwise.
    """
    number = float(value)
    if not math.isfinite(number):
        raise InvalidParameterError(name, value, "a finite number")
    return number


def in_range(name: str, value: float, low: float, high: float, *, closed_low: bool = True) -> float:
    """Return ``value`` if ``low <= value <= high`` (``low < value`` if open).

    Raises:
        InvalidParameterError: Otherwise.
    """
    number = float(value)
    above = number >= low if closed_low else number > low
    if not (math.isfinite(number) and above and number <= high):
        bracket = "[" if closed_low else "("
        raise InvalidParameterError(name, value, f"in {bracket}{low}, {high}]")
    return number
