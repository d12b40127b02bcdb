r"""Kajita (2003) ZMP preview control of the cart-table model.

The cart-table model moves the CoM at a constant height :math:`z_c` above the
ground; per horizontal axis its state is :math:`x = (c, \dot c, \ddot c)` and
its input the CoM jerk :math:`u = \dddot c`. Sampled at the control period
:math:`\Delta t` it reads

.. math::

    x_{k+1} = A x_k + B u_k, \qquad p_k = C x_k,

    A = \begin{pmatrix} 1 & \Delta t & \Delta t^2/2 \\ 0 & 1 & \Delta t \\
        0 & 0 & 1 \end{pmatrix}, \quad
    B = \begin{pmatrix} \Delta t^3/6 \\ \Delta t^2/2 \\ \Delta t \end{pmatrix},
    \quad C = \begin{pmatrix} 1 & 0 & -z_c/g \end{pmatrix},

where :math:`p` is the ZMP. The preview controller (Katayama et al. 1985, as
used by Kajita et al. 2003) minimises

.. math::

    J = \sum_k Q_e\, e_k^2 + \Delta x_k^\top Q_x \Delta x_k + R\, \Delta u_k^2,
    \qquad e_k = p_k - p^{\mathrm{ref}}_k,

over the augmented system :math:`\tilde x = (e, \Delta x)` with
:math:`\tilde A = \begin{pmatrix} 1 & CA \\ 0 & A \end{pmatrix}`,
:math:`\tilde B = \begin{pmatrix} CB \\ B \end{pmatrix}`. With :math:`P` the
solution of the discrete algebraic Riccati equation of
:math:`(\tilde A, \tilde B, \tilde Q, R)`, the control law is

.. math::

    u_k = -G_i \sum_{i=0}^{k} e_i - G_x x_k - \sum_{j=1}^{N} G_d(j)\,
    p^{\mathrm{ref}}_{k+j},

    (G_i, G_x) = (R + \tilde B^\top P \tilde B)^{-1} \tilde B^\top P \tilde A,
    \quad G_d(1) = -G_i, \quad
    G_d(j) = (R + \tilde B^\top P \tilde B)^{-1} \tilde B^\top X_{j-1},

    X_1 = -\tilde A_c^\top P \tilde I, \quad X_j = \tilde A_c^\top X_{j-1},
    \quad \tilde A_c = \tilde A - \tilde B (G_i, G_x),
    \quad \tilde I = (1, 0, 0, 0)^\top .
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.signal
from numpy.typing import ArrayLike, NDArray

from zmpq.exceptions import InvalidInputError, InvalidParameterError
from zmpq.validation import matrix, positive
from zmpq.zmp import GRAVITY

DEFAULT_PERIOD = 0.005
"""Kajita's control period, in s."""

DEFAULT_COM_HEIGHT = 0.814
"""Kajita's CoM height (HRP-2), in m."""

DEFAULT_HORIZON = 1.6
"""Kajita's preview horizon, in s."""


@dataclass(frozen=True)
class PreviewGains:
    """Gains of the preview controller for one period, height and horizon.

    Attributes:
        dt: Control period, in s.
        com_height: CoM height above the ground :math:`z_c`, in m.
        horizon: Preview horizon, in s.
        A: ``(3, 3)`` state matrix of the cart-table model.
        B: ``(3,)`` input vector (jerk to state).
        C: ``(3,)`` output row (state to ZMP).
        integral: Gain :math:`G_i` on the sum of ZMP errors, in m/s^3 per m.
        state: ``(3,)`` state gain :math:`G_x`.
        preview: ``(N,)`` preview gains :math:`G_d(1..N)` on future references.
    """

    dt: float
    com_height: float
    horizon: float
    A: NDArray
    B: NDArray
    C: NDArray
    integral: float
    state: NDArray
    preview: NDArray

    @property
    def preview_ticks(self) -> int:
        """Number of previewed reference samples :math:`N`."""
        return len(self.preview)

    @classmethod
    def compute(
        cls,
        dt: float = DEFAULT_PERIOD,
        com_height: float = DEFAULT_COM_HEIGHT,
        horizon: float = DEFAULT_HORIZON,
        qe: float = 1.0,
        qx: float = 0.0,
        r: float = 1e-6,
        gravity: float = GRAVITY,
    ) -> PreviewGains:
        """Solve the Riccati equation and the preview gains.

        Args:
            dt: Control period, in s.
            com_height: CoM height above the ground, in m.
            horizon: Preview horizon, in s (at least one period).
            qe: Weight of the ZMP error, in 1/m^2.
            qx: Weight of the state increments (same on all three states).
            r: Weight of the jerk increment, in s^6/m^2.
            gravity: Gravity, in m/s^2.

        Raises:
            InvalidParameterError: Non-positive period, height, horizon,
                ``qe`` or ``r``, negative ``qx``, horizon below one period.
        """
        dt, com_height = positive("dt", dt), positive("com_height", com_height)
        horizon, r = positive("horizon", horizon), positive("r", r)
        qe = positive("qe", qe)
        if not (math.isfinite(float(qx)) and float(qx) >= 0.0):
            raise InvalidParameterError("qx", qx, "a finite number >= 0")
        ticks = round(horizon / dt)
        if ticks < 1:
            raise InvalidParameterError("horizon", horizon, f">= dt = {dt} s")
        A, B, C = cart_table_matrices(dt, com_height, positive("gravity", gravity))
        return cls._solve(dt, com_height, horizon, A, B, C, (qe, float(qx), r), ticks)

    @classmethod
    def _solve(
        cls,
        dt: float,
        com_height: float,
        horizon: float,
        A: NDArray,
        B: NDArray,
        C: NDArray,
        weights: tuple[float, float, float],
        ticks: int,
    ) -> PreviewGains:
        qe, qx, r = weights
        A_aug = np.zeros((4, 4))
        A_aug[0, 0] = 1.0
        A_aug[0, 1:] = C @ A
        A_aug[1:, 1:] = A
        B_aug = np.concatenate([[C @ B], B])[:, None]
        Q_aug = np.diag([qe, qx, qx, qx])
        P = scipy.linalg.solve_discrete_are(A_aug, B_aug, Q_aug, np.array([[r]]))
        b = B_aug[:, 0]
        scale = 1.0 / (r + b @ P @ b)
        K = scale * (b @ P @ A_aug)
        closed_loop_T = (A_aug - np.outer(b, K)).T
        preview = np.empty(ticks)
        preview[0] = -K[0]
        preview[1:] = scale * _power_series(closed_loop_T, b, -closed_loop_T @ P[:, 0], ticks - 1)
        return cls(dt, com_height, horizon, A, B, C, float(K[0]), K[1:].copy(), preview)


def _power_series(matrix: NDArray, left: NDArray, right: NDArray, count: int) -> NDArray:
    """``[left @ matrix**j @ right for j in range(count)]`` through the eigenvalues."""
    eigenvalues, vectors = np.linalg.eig(matrix)
    weights = (left @ vectors) * np.linalg.solve(vectors, right)
    powers = eigenvalues[None, :] ** np.arange(count)[:, None]
    return np.asarray((powers @ weights).real)


def cart_table_matrices(
    dt: float, com_height: float, gravity: float = GRAVITY
) -> tuple[NDArray, NDArray, NDArray]:
    """Discrete cart-table model ``(A, B, C)`` with CoM jerk input.

    Args:
        dt: Control period, in s.
        com_height: CoM height above the ground, in m.
        gravity: Gravity, in m/s^2.
    """
    A = np.array([[1.0, dt, dt**2 / 2.0], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    B = np.array([dt**3 / 6.0, dt**2 / 2.0, dt])
    C = np.array([1.0, 0.0, -com_height / gravity])
    return A, B, C


@dataclass(frozen=True)
class PreviewResult:
    """CoM trajectory planned by the preview controller.

    Attributes:
        com: ``(N, 3, 2)`` state per tick: rows position (m), velocity (m/s),
            acceleration (m/s^2); columns the x and y axes.
        jerk: ``(N, 2)`` CoM jerk applied at each tick, in m/s^3.
        zmp: ``(N, 2)`` cart-table ZMP of the state, in m.
    """

    com: NDArray
    jerk: NDArray
    zmp: NDArray


def preview_trajectory(
    gains: PreviewGains,
    zmp_reference: ArrayLike,
    initial_state: ArrayLike | None = None,
) -> PreviewResult:
    """Run the preview controller over a whole ZMP reference, vectorised.

    The reference is held at its last value beyond its end. The closed loop
    is a linear time-invariant system driven by the reference; it is run in
    its modal coordinates with one first-order filter per mode, and the
    preview sum is a convolution.

    Args:
        gains: Preview gains.
        zmp_reference: ``(N, 2)`` ZMP reference, in m.
        initial_state: ``(3, 2)`` initial CoM state (position, velocity,
            acceleration per axis); default: at rest above the first
            reference point.

    Returns:
        The CoM trajectory, its jerk and its cart-table ZMP.
    """
    reference = matrix("zmp_reference", zmp_reference, 2)
    x0 = _initial_state(reference, initial_state)
    feedforward = _preview_sum(gains, reference)
    closed_loop, input_matrix = _closed_loop(gains)
    drive = np.stack([reference, feedforward], axis=1)  # (N, 2 inputs, 2 axes)
    eigenvalues, modes = np.linalg.eig(closed_loop)
    to_modes = np.linalg.inv(modes)
    forcing = (to_modes @ input_matrix) @ drive
    start = to_modes @ np.vstack([np.zeros((1, 2)), x0])
    modal = np.empty(forcing.shape, dtype=complex)
    modal[0] = start
    for m, eigenvalue in enumerate(eigenvalues):
        zi = (eigenvalue * start[m])[None, :]
        out, _ = scipy.signal.lfilter([1.0], [1.0, -eigenvalue], forcing[:-1, m], 0, zi)
        modal[1:, m] = out
    states = (modes @ modal).real
    return _result(gains, reference, states, feedforward)


def _initial_state(reference: NDArray, initial_state: ArrayLike | None) -> NDArray:
    if initial_state is None:
        x0 = np.zeros((3, 2))
        x0[0] = reference[0]
        return x0
    x0 = np.asarray(initial_state, dtype=float)
    if x0.shape != (3, 2) or not np.isfinite(x0).all():
        raise InvalidInputError("initial_state", initial_state, "must be finite, shape (3, 2)")
    return x0


def _preview_sum(gains: PreviewGains, reference: NDArray) -> NDArray:
    """``f_k = sum_j G_d(j) r_{k+j}``, the reference held after its end."""
    ticks = gains.preview_ticks
    padded = np.vstack([reference[1:], np.repeat(reference[-1:], ticks, axis=0)])
    kernel = gains.preview[::-1, None]
    return scipy.signal.oaconvolve(padded, kernel, mode="valid", axes=0)[: len(reference)]


def _closed_loop(gains: PreviewGains) -> tuple[NDArray, NDArray]:
    """Closed loop on ``z_k = (sum_{i<k} e_i, x_k)`` driven by ``(r_k, f_k)``."""
    A, B, C, gi, gx = gains.A, gains.B, gains.C, gains.integral, gains.state
    closed_loop = np.zeros((4, 4))
    closed_loop[0, 0] = 1.0
    closed_loop[0, 1:] = C
    closed_loop[1:, 0] = -gi * B
    closed_loop[1:, 1:] = A - np.outer(B, gi * C + gx)
    input_matrix = np.zeros((4, 2))
    input_matrix[0, 0] = -1.0
    input_matrix[1:, 0] = gi * B
    input_matrix[1:, 1] = -B
    return closed_loop, input_matrix


def _result(
    gains: PreviewGains, reference: NDArray, states: NDArray, feedforward: NDArray
) -> PreviewResult:
    com = states[:, 1:]
    zmp = gains.C @ com
    error_sums = states[:, 0] + zmp - reference
    jerk = -gains.integral * error_sums - gains.state @ com
    return PreviewResult(com=com, jerk=jerk - feedforward, zmp=zmp)


class PreviewController:
    """Streaming preview controller: one control tick per call.

    Args:
        gains: Preview gains.
        initial_state: ``(3, 2)`` initial CoM state (position, velocity,
            acceleration per axis, in SI units).
    """

    def __init__(self, gains: PreviewGains, initial_state: ArrayLike) -> None:
        self.gains = gains
        self._state = _initial_state(np.zeros((1, 2)), initial_state).copy()
        self._error_sum = np.zeros(2)

    @property
    def state(self) -> NDArray:
        """Current ``(3, 2)`` CoM state."""
        return self._state.copy()

    @property
    def zmp(self) -> NDArray:
        """Cart-table ZMP of the current state, in m."""
        return np.asarray(self.gains.C @ self._state)

    def step(self, zmp_preview: ArrayLike) -> NDArray:
        """Advance one period.

        Args:
            zmp_preview: ``(N + 1, 2)`` reference from the current tick on:
                row 0 is :math:`p^{\\mathrm{ref}}_k`, rows 1..N the previewed
                :math:`p^{\\mathrm{ref}}_{k+1..k+N}`, in m.

        Returns:
            The jerk applied during this period, ``(2,)``, in m/s^3.
        """
        window = matrix("zmp_preview", zmp_preview, 2)
        if len(window) != self.gains.preview_ticks + 1:
            raise InvalidParameterError(
                "zmp_preview",
                f"{len(window)} rows",
                f"{self.gains.preview_ticks + 1} rows",
            )
        self._error_sum += self.gains.C @ self._state - window[0]
        jerk = (
            -self.gains.integral * self._error_sum
            - self.gains.state @ self._state
            - self.gains.preview @ window[1:]
        )
        self._state = self.gains.A @ self._state + np.outer(self.gains.B, jerk)
        return np.asarray(jerk)
