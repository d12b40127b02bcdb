r"""Compiled assembly of the stabilizer QP: the arithmetic of :mod:`zmpq.stabilizer.qp`.

A control tick needs about a hundred small matrix operations after the model
update. Run one by one from Python, each costs a microsecond of interpreter
and NumPy dispatch, which alone would exceed the 150 us budget of a 1 kHz
tick; compiled together with Numba (``cache=True``: compiled once per
machine, then loaded) they take a few microseconds. Every function here is
plain array arithmetic on arguments prepared by :func:`~zmpq.stabilizer.qp.build_qp`,
which documents the formulation; the functions are also callable from Python.

Arrays use the layout of :class:`~zmpq.stabilizer.qp.QpLayout`: ``y`` holds
the ``n_free`` swing-leg accelerations then the corner forces, and the map to
the physical variables is stored augmented as :math:`[S \mid x_0]`.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray


@njit(cache=True)
def sole_acceleration(
    velocity: NDArray, height: float, rotation: NDArray, stiffness: float, damping: float
) -> NDArray:
    r"""Stabilising acceleration :math:`a^* = -K_d \nu - K_p e` of a stance sole ``(6,)``.

    Args:
        velocity: Sole spatial velocity ``(6,)`` (world axes), in m/s and rad/s.
        height: Sole height above the ground, in m.
        rotation: Sole-to-world rotation ``(3, 3)``.
        stiffness: :math:`K_p`, in 1/s^2.
        damping: :math:`K_d`, in 1/s.

    The error :math:`e` holds the height and the tilt :math:`e_z \times n =
    (-n_y, n_x, 0)` of the sole normal :math:`n`.
    """
    acceleration = -damping * velocity
    acceleration[2] -= stiffness * height
    acceleration[3] += stiffness * rotation[1, 2]
    acceleration[4] -= stiffness * rotation[0, 2]
    return acceleration


@njit(cache=True)
def eliminate(
    system: tuple[NDArray, NDArray, NDArray], layout: tuple[NDArray, NDArray, NDArray]
) -> NDArray:
    r"""The augmented map :math:`[S \mid x_0]` that satisfies every equality.

    Args:
        system: The equalities from :func:`equality_system`.
        layout: Velocity indices of the dependent accelerations ``(6 + 6 s,)``,
            of the free ones, and ``[S | x0]`` with its constant rows filled in.

    Raises:
        numpy.linalg.LinAlgError: The dependent block is singular.
    """
    dependent, free, template = layout
    square, base, legs = system
    # the force columns of the right-hand side vanish below the base rows: solve for
    # the first six columns of E_D^-1 and for the sole rows, then combine
    inverse = np.linalg.solve(square, legs)
    solved = np.ascontiguousarray(inverse[:, :6]) @ base
    n_free, n = free.shape[0], template.shape[1] - 1
    solved[:, :n_free] += inverse[:, 6 : 6 + n_free]
    solved[:, n] += inverse[:, 6 + n_free]
    full = template.copy()
    for j in range(square.shape[0]):
        full[dependent[j]] = solved[j]
    return full


@njit(cache=True)
def equality_system(
    dynamics: tuple[NDArray, NDArray, NDArray],
    soles: tuple[NDArray, NDArray, NDArray, NDArray, NDArray],
    stance: NDArray,
    gains: tuple[float, float],
    dependent: NDArray,
    free: NDArray,
) -> tuple[NDArray, NDArray, NDArray]:
    r"""The equalities :math:`E_D \ddot q_D = e - E_F \ddot q_F - E_f f`, for :func:`eliminate`.

    Args:
        dynamics: Symmetric :math:`M` ``(nv, nv)``, :math:`h` ``(nv,)``, and
            the stacked corner Jacobians ``(3 * corners, nv)``.
        soles: Rotations, positions, Jacobians, drifts and velocities of both
            soles (:class:`~zmpq.stabilizer.model_state.FrameStack`).
        stance: Positions of the stance soles in those stacks.
        gains: Stance-sole stiffness (1/s^2) and damping (1/s).
        dependent: Velocity indices of the dependent accelerations ``(6 + 6 s,)``.
        free: Velocity indices of the free ones.

    Returns:
        ``E_D`` (square); the base rows of :math:`[-E_F, -E_f, e]`; and
        :math:`[I_6; 0]` beside the sole rows of :math:`[-E_F, e]` (zero on
        the base rows), the right-hand sides of the one LU solve.
    """
    mass_matrix, nonlinear_effects, contact_jacobian = dynamics
    rotations, positions, jacobians, drifts, velocities = soles
    nv, n_stance, n_free = mass_matrix.shape[0], stance.shape[0], free.shape[0]
    n, rows = n_free + contact_jacobian.shape[0], 6 + 6 * stance.shape[0]
    equalities = np.empty((rows, nv))  # E over all accelerations
    base = np.empty((6, n + 1))
    legs = np.zeros((rows, 6 + n_free + 1))
    equalities[:6] = mass_matrix[:6]
    base[:, n_free:n] = contact_jacobian[:, :6].T
    base[:, n] = -nonlinear_effects[:6]
    for i in range(6):
        legs[i, i] = 1.0
    for i in range(n_stance):
        side = stance[i]
        equalities[6 + 6 * i : 12 + 6 * i] = jacobians[side]
        target = sole_acceleration(
            velocities[side], positions[side, 2], rotations[side], gains[0], gains[1]
        )
        legs[6 + 6 * i : 12 + 6 * i, 6 + n_free] = target - drifts[side]
    for j in range(n_free):
        base[:, j] = -equalities[:6, free[j]]
        legs[6:, 6 + j] = -equalities[6:, free[j]]
    square = np.empty((rows, rows))
    for j in range(rows):
        square[:, j] = equalities[:, dependent[j]]
    return square, base, legs


@njit(cache=True)
def project_cost(
    full: NDArray,
    motion: tuple[NDArray, NDArray, NDArray],
    force: tuple[NDArray, NDArray, NDArray],
    n_free: int,
    regularization: float,
) -> tuple[NDArray, NDArray]:
    r"""Hessian and linear term on ``y`` of the weighted task rows.

    Each block is ``(A, b, s)``: task rows, targets and the scale
    :math:`\sqrt w` of each row. With the scaled acceleration rows, :math:`X =
    A S` and :math:`r = A x_0 - b`: :math:`P = X^\top X`, :math:`p = X^\top r`;
    the force rows act on the forces, the last entries of ``y``;
    ``regularization`` is added on the diagonal.
    """
    rows, targets, scales = motion
    nv, n = rows.shape[1], full.shape[1] - 1
    scaled = rows * scales.reshape(-1, 1)
    projected = scaled @ np.ascontiguousarray(full[:nv])  # [X | A x0]
    residual = projected[:, n] - targets * scales
    matrix = np.ascontiguousarray(projected[:, :n])
    hessian = matrix.T @ matrix
    linear = matrix.T @ residual
    rows, targets, scales = force
    for r in range(rows.shape[0]):  # force rows are sparse (the regularisation's are I)
        nonzero = np.flatnonzero(rows[r])
        weight = scales[r] ** 2
        for a in nonzero:
            entry = weight * rows[r, a]
            linear[n_free + a] -= entry * targets[r]
            for b in nonzero:
                hessian[n_free + a, n_free + b] += entry * rows[r, b]
    for i in range(n):
        hessian[i, i] += regularization
    return hessian, linear


@njit(cache=True)
def torque_map(
    mass_matrix: NDArray,
    nonlinear_effects: NDArray,
    contact_jacobian: NDArray,
    full: NDArray,
    n_free: int,
) -> tuple[NDArray, NDArray]:
    r"""Actuated rows :math:`\tau = M_a \ddot q + h_a - (J_c^\top)_a f` as ``(T, t)`` on ``y``."""
    nv, n = mass_matrix.shape[0], full.shape[1] - 1
    torque = np.ascontiguousarray(mass_matrix[6:]) @ np.ascontiguousarray(full[:nv])
    torque[:, n_free:n] -= contact_jacobian[:, 6:].T
    return torque[:, :n].copy(), torque[:, n] + nonlinear_effects[6:]


@njit(cache=True)
def joint_acceleration_bounds(
    joint_positions: NDArray,
    joint_velocities: NDArray,
    lower_limits: NDArray,
    upper_limits: NDArray,
    horizon: float,
    cap: float,
) -> tuple[NDArray, NDArray]:
    r"""Least and largest joint accelerations, in rad/s^2.

    The joints coasting over the horizon :math:`T` (s) stay within their
    limits, :math:`q + \dot q T + \ddot q T^2 / 2 \in [q_{min}, q_{max}]`, and
    :math:`|\ddot q| \le` ``cap``.
    """
    coast = joint_positions + joint_velocities * horizon  # [rad]
    scale = 2.0 / horizon**2  # [1/s^2]
    low = np.minimum(np.maximum(scale * (lower_limits - coast), -cap), cap)
    high = np.minimum(np.maximum(scale * (upper_limits - coast), -cap), cap)
    return np.minimum(low, high), np.maximum(low, high)


@njit(cache=True)
def constraints(
    torque: NDArray,
    torque_offset: NDArray,
    torque_limits: NDArray,
    full: NDArray,
    acceleration_bounds: tuple[NDArray, NDArray],
    joints: tuple[NDArray, NDArray, NDArray],
    layout_arrays: tuple[NDArray, NDArray, NDArray],
) -> tuple[NDArray, NDArray, NDArray]:
    """``G`` and the stacked bounds ``[lb; -inf]``, ``[ub; h]`` on ``y``.

    ``G`` holds the torque rows, the friction rows and the stance-leg
    acceleration rows; the first ``len(y)`` bounds are the variables' own,
    the rest bound ``G y`` (below by ``-1e30``, DAQP's "no bound", the value
    qpsolvers passes it too). This is the layout DAQP takes, so the arrays
    reach it without a copy.

    Args:
        torque: ``T`` ``(12, n)``.
        torque_offset: ``t`` ``(12,)``, in N m.
        torque_limits: ``(12,)``, in N m.
        full: ``[S | x0]``.
        acceleration_bounds: Least and largest joint accelerations ``(12,)`` each.
        joints: Module-order positions of the free joints, of the stance-leg
            joints, and the velocity indices of the stance-leg joints.
        layout_arrays: ``G`` with the friction rows, and the stacked bounds
            before the joint and torque limits, of the layout.
    """
    template, lower_template, upper_template = layout_arrays
    free_joints, dependent_joints, dependent_rows = joints
    low, high = acceleration_bounds
    matrix = template.copy()
    lower, upper = lower_template.copy(), upper_template.copy()
    n, rows = full.shape[1] - 1, dependent_joints.shape[0]
    vector = upper[n:]  # h, a view
    matrix[:12], matrix[12:24] = torque, -torque
    vector[:12] = torque_limits - torque_offset
    vector[12:24] = torque_limits + torque_offset
    start = matrix.shape[0] - 2 * rows
    for i in range(rows):
        row, joint = full[dependent_rows[i]], dependent_joints[i]
        matrix[start + i], matrix[start + rows + i] = row[:n], -row[:n]
        vector[start + i], vector[start + rows + i] = high[joint] - row[n], row[n] - low[joint]
    for i in range(free_joints.shape[0]):
        lower[i], upper[i] = low[free_joints[i]], high[free_joints[i]]
    return matrix, lower, upper


@njit(cache=True)
def assemble(
    dynamics: tuple[NDArray, NDArray, NDArray],
    soles: tuple[NDArray, NDArray, NDArray, NDArray, NDArray],
    tasks: tuple[tuple[NDArray, NDArray, NDArray], tuple[NDArray, NDArray, NDArray]],
    joints: tuple[NDArray, NDArray, NDArray, NDArray, NDArray],
    layout: tuple[NDArray, ...],
    scalars: tuple[float, float, float, float, float],
) -> tuple[NDArray, ...]:
    """The whole QP of one tick, in one compiled call: the functions above in turn.

    Args:
        dynamics: :math:`M`, :math:`h` and the stacked corner Jacobians (see
            :func:`equality_system`).
        soles: Both soles' stacks (see :func:`equality_system`).
        tasks: Acceleration and force task rows (see :func:`project_cost`).
        joints: Leg joint positions, velocities, lower and upper limits (rad)
            and torque limits (N m), module order.
        layout: Stance positions in the sole stacks, dependent and free
            velocity indices, ``[S | x0]`` template, module positions of the
            free and the stance-leg joints, velocity indices of the
            stance-leg joints, ``G`` template, lower and upper bound templates.
        scalars: Stance-sole stiffness (1/s^2) and damping (1/s),
            joint-limit horizon (s), acceleration cap (rad/s^2), regularization.

    Returns:
        ``(P, q, G, [lb; -inf], [ub; h], S, x0, T, t)``, bounds stacked
        as in :func:`constraints`.
    """
    stance, dependent, free, template = layout[0], layout[1], layout[2], layout[3]
    system = equality_system(dynamics, soles, stance, (scalars[0], scalars[1]), dependent, free)
    full = eliminate(system, (dependent, free, template))
    n_free = free.shape[0]
    hessian, linear = project_cost(full, tasks[0], tasks[1], n_free, scalars[4])
    torque, offset = torque_map(dynamics[0], dynamics[1], dynamics[2], full, n_free)
    limits = joint_acceleration_bounds(
        joints[0], joints[1], joints[2], joints[3], scalars[2], scalars[3]
    )
    matrix, lower, upper = constraints(
        torque,
        offset,
        joints[4],
        full,
        limits,
        (layout[4], layout[5], layout[6]),
        (layout[7], layout[8], layout[9]),
    )
    n = full.shape[1] - 1
    return (
        hessian,
        linear,
        matrix,
        lower,
        upper,
        full[:, :n].copy(),
        full[:, n].copy(),
        torque,
        offset,
    )
