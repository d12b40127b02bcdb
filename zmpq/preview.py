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

Kajita's law stops the preview sum at :math:`N`. zmpq holds the reference
beyond the horizon at its last previewed value instead, adding
:math:`G_{\mathrm{tail}}\, p^{\mathrm{ref}}_{k+N}` with
:math:`G_{\mathrm{tail}} = \sum_{j > N} G_d(j)
= (R + \tilde B^\top P \tilde B)^{-1} \tilde B^\top (\tilde A_c^\top)^{N-1}
(I - \tilde A_c^\top)^{-1} X_1`, which makes the plan independent of where
the world origin is (see :meth:`PreviewGains.compute`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg
import scipy.signal
from numpy.typing import ArrayLike, NDArray

from zmpq.biped import Biped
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
    r"""Gains of the preview controller for one period, height and horizon.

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
        tail: :math:`\sum_{j > N} G_d(j)`, the weight of the reference beyond
            the horizon, taken equal to the last previewed one; 0 for
            Kajita's law, which drops it (see :meth:`compute`).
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
    tail: float = 0.0

    @property
    def preview_ticks(self) -> int:
        """Number of previewed reference samples :math:`N`."""
        return len(self.preview)

    @property
    def window(self) -> NDArray:
        """``(N,)`` gains applied to the previewed samples, the tail on the last."""
        gains = self.preview.copy()
        gains[-1] += self.tail
        return gains

    @classmethod
    def for_biped(
        cls, biped: Biped, dt: float = DEFAULT_PERIOD, horizon: float = DEFAULT_HORIZON
    ) -> PreviewGains:
        """Gains with Kajita's weights at the robot's own CoM height.

        The height is that of the CoM above the soles at the reference
        configuration, in m.
        """
        q = biped.reference_configuration()
        soles = biped.foot_placements(q)
        ground = 0.5 * (soles["left"].translation[2] + soles["right"].translation[2])
        return cls.compute(dt, float(biped.com(q)[2] - ground), horizon)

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
        hold_beyond_horizon: bool = True,
    ) -> PreviewGains:
        r"""Solve the Riccati equation and the preview gains.

        Kajita's law sums the preview over the horizon only, as if the
        reference beyond it were zero, that is at the world origin: at rest
        over a constant reference :math:`r` it commands the jerk
        :math:`-(G_{x,1} + \sum_{j \le N} G_d(j))\, r \ne 0`, so the plan depends
        on where the origin is (a walk 1 m away plans its ZMP 13 cm
        differently). Since :math:`\sum_{j \ge 1} G_d(j) = -G_{x,1}`, holding
        the reference beyond the horizon at its last previewed value, the
        default, makes the law the same wherever the walk is.

        Args:
            dt: Control period, in s.
            com_height: CoM height above the ground, in m.
            horizon: Preview horizon, in s (at least one period).
            qe: Weight of the ZMP error, in 1/m^2.
            qx: Weight of the state increments (same on all three states).
            r: Weight of the jerk increment, in s^6/m^2.
            gravity: Gravity, in m/s^2.
            hold_beyond_horizon: Hold the reference beyond the horizon
                (``tail`` gain) rather than drop it (Kajita's law).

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
        gains = cls._solve(dt, com_height, horizon, A, B, C, (qe, float(qx), r), ticks)
        return gains if hold_beyond_horizon else replace(gains, tail=0.0)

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
        first = -closed_loop_T @ P[:, 0]  # X_1
        preview = np.empty(ticks)
        preview[0] = -K[0]
        preview[1:] = scale * _power_series(closed_loop_T, b, first, ticks - 1)
        tail = scale * _series_tail(closed_loop_T, b, first, ticks - 1)
        return cls(dt, com_height, horizon, A, B, C, float(K[0]), K[1:].copy(), preview, tail)


def _power_series(matrix: NDArray, left: NDArray, right: NDArray, count: int) -> NDArray:
    """``[left @ matrix**j @ right for j in range(count)]`` by doubling (no eigenvectors)."""
    columns = right[:, None]
    power = matrix
    while columns.shape[1] < count:
        columns = np.hstack([columns, power @ columns])
        power = power @ power
    return np.asarray(left @ columns[:, :count])


def _series_tail(matrix: NDArray, left: NDArray, right: NDArray, start: int) -> float:
    """``sum_{j >= start} left @ matrix**j @ right`` for a stable ``matrix``."""
    identity = np.eye(len(matrix))
    rest = np.linalg.solve(identity - matrix, right)
    return float(left @ np.linalg.matrix_power(matrix, start) @ rest)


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
    startup_ticks: int | None = None,
) -> PreviewResult:
    r"""Run the preview controller over a whole ZMP reference, vectorised.

    The reference is held at its last value beyond its end. The preview sum
    is a convolution; the closed loop, a linear time-invariant system driven
    by the reference, is run block by block (see :func:`simulate_linear`).

    A controller that starts at rest while a change of the reference is
    already inside its horizon must catch up at once: the ZMP kicks away from
    the reference in the first ticks (15 cm for a weight shift 0.8 s ahead
    with Kajita's 1.6 s). With ``startup_ticks`` :math:`n_0`, the preview at
    tick :math:`k` sees only :math:`\min(N, n_0 + k)` samples ahead and holds
    the last one seen beyond them: it starts as long as the standing phase
    and grows one sample per tick up to the full horizon.

    Args:
        gains: Preview gains.
        zmp_reference: ``(N, 2)`` ZMP reference, in m.
        initial_state: ``(3, 2)`` initial CoM state (position, velocity,
            acceleration per axis); default: at rest above the first
            reference point.
        startup_ticks: Samples the preview sees at the first tick (``None``:
            the full horizon from the start, Kajita's controller).

    Returns:
        The CoM trajectory, its jerk and its cart-table ZMP.
    """
    reference = matrix("zmp_reference", zmp_reference, 2)
    x0 = _initial_state(reference, initial_state)
    feedforward = _preview_sum(gains, reference)
    if startup_ticks is not None:
        _start_up(gains, reference, feedforward, max(1, int(startup_ticks)))
    closed_loop, input_matrix = _closed_loop(gains)
    drive = np.stack([reference, feedforward], axis=1)  # (N, 2 inputs, 2 axes)
    forcing = np.einsum("ij,kja->kia", input_matrix, drive, optimize=True)
    states = simulate_linear(closed_loop, np.vstack([np.zeros((1, 2)), x0]), forcing)
    return _result(gains, reference, states, feedforward)


def simulate_linear(
    transition: NDArray, initial: NDArray, forcing: NDArray, block: int = 16
) -> NDArray:
    r"""Simulate the linear system :math:`z_{k+1} = M z_k + g_k` without a per-tick loop.

    It returns the states :math:`z_0` to :math:`z_{N-1}`. The ticks are cut in blocks of
    length :math:`L`; inside a block
    :math:`z_{bL+j} = M^j z_{bL} + \sum_{i<j} M^{j-1-i} g_{bL+i}`, the second
    term for every block at once as one product with the block Toeplitz
    matrix of the powers of :math:`M`. The block starts obey the same kind of
    recursion, :math:`z_{(b+1)L} = M^L z_{bL} + \ldots`, and are simulated
    the same way, down to a loop of at most :math:`L` steps. No eigendecomposition is involved, so a
    nearly defective :math:`M` (the cart-table closed loop has a double pole)
    costs no accuracy.

    Args:
        transition: ``(n, n)`` matrix :math:`M`.
        initial: ``(n, m)`` initial states (``m`` independent columns).
        forcing: ``(N, n, m)`` inputs :math:`g_k`.
        block: Block length :math:`L`.

    Returns:
        ``(N, n, m)`` states.
    """
    ticks, size, columns = forcing.shape
    if ticks <= block:
        return _simulate_loop(transition, initial, forcing)
    blocks = -(-ticks // block)
    padded = np.zeros((blocks * block, size, columns))
    padded[:ticks] = forcing
    powers = np.empty((block + 1, size, size))
    powers[0] = np.eye(size)
    for j in range(block):
        powers[j + 1] = transition @ powers[j]
    lags = np.arange(block)[:, None] - np.arange(block)[None, :] - 1
    lagged = powers[np.clip(lags, 0, block)].transpose(0, 2, 1, 3)  # [j, a, i, c]
    toeplitz = np.where((lags >= 0)[:, None, :, None], lagged, 0.0).reshape(block * size, -1)
    grouped = padded.reshape(blocks, block * size, columns)
    free = (toeplitz @ grouped).reshape(blocks, block, size, columns)
    ends = np.concatenate(powers[block - 1 :: -1], axis=1) @ grouped  # (blocks, n, m)
    starts = simulate_linear(powers[block], initial, ends, block)
    stacked = powers[:block].reshape(block * size, size)
    from_starts = np.tensordot(starts, stacked, axes=([1], [1]))  # (blocks, m, L n)
    states = from_starts.transpose(0, 2, 1).reshape(blocks, block, size, columns) + free
    return states.reshape(blocks * block, size, columns)[:ticks]


def _simulate_loop(transition: NDArray, initial: NDArray, forcing: NDArray) -> NDArray:
    states = np.empty(forcing.shape)
    state = initial
    for tick, force in enumerate(forcing):
        states[tick] = state
        state = transition @ state + force
    return states


def _initial_state(reference: NDArray, initial_state: ArrayLike | None) -> NDArray:
    if initial_state is None:
        x0 = np.zeros((3, 2))
        x0[0] = reference[0]
        return x0
    return _com_state(initial_state)


def _com_state(value: ArrayLike) -> NDArray:
    state = np.array(value, dtype=float)
    if state.shape != (3, 2) or not np.isfinite(state).all():
        raise InvalidInputError("initial_state", value, "must be finite, shape (3, 2)")
    return state


def _preview_sum(gains: PreviewGains, reference: NDArray) -> NDArray:
    """``f_k = sum_j G_d(j) r_{k+j}``, the reference held after its end."""
    ticks = gains.preview_ticks
    padded = np.vstack([reference[1:], np.repeat(reference[-1:], ticks, axis=0)])
    kernel = gains.window[::-1, None]
    return scipy.signal.oaconvolve(padded, kernel, mode="valid", axes=0)[: len(reference)]


def startup_window(window: NDArray, visible: int) -> NDArray:
    """A preview window ``(N + 1, 2)`` that holds its sample ``visible`` beyond it."""
    held = np.array(window, dtype=float)
    held[visible + 1 :] = held[visible]
    return held


def _start_up(gains: PreviewGains, reference: NDArray, feedforward: NDArray, startup: int) -> None:
    """Overwrite the preview sum of the first ticks with the growing preview."""
    horizon = gains.preview_ticks
    ticks = min(max(horizon - startup, 0), len(reference))
    if ticks == 0:
        return
    visible = startup + np.arange(ticks)  # (K,) samples seen at tick k
    padded = np.vstack([reference, np.repeat(reference[-1:], horizon + 1, axis=0)])
    lags = np.arange(1, horizon + 1)
    seen = np.minimum(lags[None, :], visible[:, None])  # (K, N) lag actually read
    rows = np.arange(ticks)[:, None] + seen
    feedforward[:ticks] = np.einsum("j,kja->ka", gains.window, padded[rows])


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
    zmp = np.tensordot(com, gains.C, axes=([1], [0]))
    error_sums = states[:, 0] + zmp - reference
    jerk = -gains.integral * error_sums - np.tensordot(com, gains.state, axes=([1], [0]))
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
        self._state = _com_state(initial_state)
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
            raise InvalidInputError(
                "zmp_preview",
                f"{len(window)} rows",
                f"must have {self.gains.preview_ticks + 1} rows (now and the horizon)",
            )
        self._error_sum += self.gains.C @ self._state - window[0]
        jerk = (
            -self.gains.integral * self._error_sum
            - self.gains.state @ self._state
            - self.gains.window @ window[1:]
        )
        self._state = self.gains.A @ self._state + np.outer(self.gains.B, jerk)
        return np.asarray(jerk)
