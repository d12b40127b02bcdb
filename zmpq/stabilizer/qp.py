r"""Build the stabilizer's inverse-dynamics QP as a :class:`qpsolvers.Problem`.

The physical variables are :math:`x = (\ddot q, f)`: the ``nv = 18``
generalized accelerations and the forces :math:`f_k \in \mathbb{R}^3` (world
axes) at the four corners of every stance sole. A corner force :math:`f_k`
at :math:`p_k` acts through the corner's linear Jacobian :math:`J_k`, so the
generalized contact force is :math:`J_c^\top f` with :math:`J_c` the stacked
corner Jacobians.

Equality constraints, :math:`6 + 6 s` rows for :math:`s` stance soles:

.. math::

    M_u \ddot q + h_u = (J_c^\top)_u f
    \quad \text{(floating base, 6 rows)}, \qquad
    J_s \ddot q + \dot J_s \dot q = a_s^*
    \quad \text{(each stance sole, 6 rows)},

with :math:`a_s^* = -K_d \nu_s - K_p e_s` damping the sole velocity
:math:`\nu_s` and correcting its height and tilt error :math:`e_s`.

The equalities are eliminated rather than handed to the backend. Their
matrix restricted to the *dependent* accelerations :math:`\ddot q_D` (the
floating base and the joints of the stance legs) is square, ``6 + 6 s`` by
``6 + 6 s``, and invertible while no stance knee is straight: the base
dynamics fix the base, each stance leg's six joints fix its sole. So

.. math::

    \ddot q_D = E_D^{-1} (e - E_F \ddot q_F - E_f f), \qquad
    x = S y + x_0, \quad y = (\ddot q_F, f),

with :math:`\ddot q_F` the accelerations of the swing-leg joints. The QP is
solved in :math:`y`: 24 variables in double support, 18 in single support,
no equality left; dynamics and stance-sole accelerations hold by
construction. The backend's work then shrinks with the problem (DAQP adds
each equality to its working set one by one), which the stabilizer's
1 kHz budget needs (``bench/bench_stabilizer.py``).

Inequality constraints on :math:`y`: torque limits :math:`|\tau| \le
\tau_{max}` on :math:`\tau = M_a \ddot q + h_a - (J_c^\top)_a f`; inner
linearised friction pyramids :math:`|f_{k,x}|, |f_{k,y}| \le (\mu/\sqrt 2)
f_{k,z}`; joint accelerations that keep :math:`q + \dot q T + \ddot q T^2 /
2` inside the URDF limits over the horizon :math:`T` (rows for the dependent
joints, bounds for the free ones); unilateral contact :math:`f_{k,z} \ge
f_{min}` (bounds). Since every corner lies in its sole (inset by
``cop_inset``) and pushes, the ZMP is a convex combination of corners: it
lies in the support polygon by construction.

Cost: the sum of the tasks' :math:`\tfrac{w}{2}\lVert A x_B - b\rVert^2`,
carried to :math:`y` through :math:`S`, plus a tiny Tikhonov term on
:math:`y` that keeps the Hessian positive definite.

This module gathers the inputs (model quantities, task rows, the cached
layout of the stance); the arithmetic runs compiled in
:mod:`zmpq.stabilizer.assembly`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
import qpsolvers
from numpy.typing import NDArray

from zmpq.description import SIDES
from zmpq.stabilizer import assembly
from zmpq.stabilizer.model_state import CORNERS_PER_SOLE, ModelState, stance_indices
from zmpq.stabilizer.settings import StabilizerSettings
from zmpq.stabilizer.tasks.task import Task
from zmpq.walk_plan import WalkPlan

UNBOUNDED = 1e6
"""Bound used for variables without a limit (tangential forces)."""

NO_BOUND = 1e30
"""DAQP's "no bound" (what qpsolvers passes it below ``G y``)."""

PYRAMID_FACES = 4
"""Rows of the linearised friction cone at each corner."""

REGULARIZATION = 1e-8
"""Tikhonov weight on every QP variable, keeping the Hessian positive definite."""


class StabilizerProblem(qpsolvers.Problem):
    r"""The stabilizer QP in :math:`y` plus what is needed to read its solution.

    A :class:`qpsolvers.Problem` (``P, q, G, h, lb, ub``; no equality) in the
    variables :math:`y = (\ddot q_F, f)`, with:

    Attributes:
        nv: Number of generalized accelerations.
        stance: Sides whose corner forces are the last entries of ``y``.
        free_indices: Velocity indices of the accelerations :math:`\ddot q_F`
            at the start of ``y`` (the swing-leg joints).
        full_matrix: ``(nv + 3 * corners, len(y))`` map :math:`S`.
        full_offset: Offset :math:`x_0` with :math:`x = S y + x_0`.
        corners_in_world: ``(4 * len(stance), 3)`` corner positions, in m.
        torque_matrix: ``(12, len(y))`` map :math:`T` with :math:`\tau = T y + t`.
        torque_offset: ``(12,)`` offset :math:`t`, in N m.
        contact_jacobian_transpose: ``(nv, 3 * corners)`` :math:`J_c^\top`.
        stacked_lower: ``[lb; -1e30]``, the lower bounds of ``y`` then of
            ``G y`` (none), as DAQP takes them.
        stacked_upper: ``[ub; h]`` (``ub`` and ``h`` are views of it).

    DAQP, called directly, reads the stacked bounds: change ``h``, ``lb`` or
    ``ub`` in place, not by assigning new arrays.
    """

    def __init__(
        self,
        arrays: tuple[NDArray, ...],
        full: tuple[NDArray, NDArray],
        torque: tuple[NDArray, NDArray],
        state: ModelState,
        layout: QpLayout,
    ) -> None:
        hessian, linear, matrix, lower, upper = arrays
        n = len(linear)
        super().__init__(hessian, linear, matrix, upper[n:], None, None, lower[:n], upper[:n])
        self.stacked_lower, self.stacked_upper = lower, upper
        self.nv = layout.nv
        self.stance = layout.stance
        self.free_indices = layout.free
        self.full_matrix, self.full_offset = full
        self.contact_jacobian_transpose = state.contact_jacobian.T
        self.corners_in_world = state.contact_corners
        self.torque_matrix, self.torque_offset = torque

    def full_solution(self, y: NDArray) -> NDArray:
        r"""The physical variables :math:`x = (\ddot q, f) = S y + x_0`."""
        return self.full_matrix.dot(y) + self.full_offset


def build_qp(
    state: ModelState,
    tasks: Sequence[Task],
    plan: WalkPlan,
    tick: int,
    settings: StabilizerSettings,
) -> StabilizerProblem:
    """The inverse-dynamics QP of one control tick (see the module docstring).

    Args:
        state: The controller's model evaluated at the measured state
            (``state.stance`` names the soles in contact).
        tasks: Weighted costs.
        plan: Walk references.
        tick: Current tick of ``plan``.
        settings: Gains and limits.

    Raises:
        numpy.linalg.LinAlgError: The dependent accelerations are not
            determined (a stance leg at a singularity).
    """
    layout = qp_layout(
        state.nv,
        state.stance,
        state.leg_velocity_indices,
        state.biped.friction,
        settings.min_normal_force,
    )
    soles = state.soles
    *arrays, full_matrix, full_offset, torque, offset = assembly.assemble(
        (state.mass_matrix, state.nonlinear_effects, state.contact_jacobian),
        (soles.rotations, soles.positions, soles.jacobians, soles.drifts, soles.velocities),
        task_rows(state, tasks, plan, tick),
        (
            state.q[state.joint_q_index],
            state.v[state.joint_v_index],
            state.joint_lower_limits,
            state.joint_upper_limits,
            state.torque_limits,
        ),
        layout.compiled,
        (
            settings.contact_stiffness,
            settings.contact_damping,
            settings.joint_limit_horizon,
            settings.max_joint_acceleration,
            REGULARIZATION,
        ),
    )
    return StabilizerProblem(
        tuple(arrays), (full_matrix, full_offset), (torque, offset), state, layout
    )


def stance_sole_acceleration(state: ModelState, side: str, settings: StabilizerSettings) -> NDArray:
    r"""Stabilising acceleration :math:`a_s^* = -K_d \nu_s - K_p e_s` of a stance sole.

    The error :math:`e_s` holds the sole height above the ground ``z = 0`` (m)
    and its tilt :math:`e_z \times n` (rad for small angles, :math:`n` the sole
    normal); the horizontal position and the yaw where the foot landed are
    kept, not corrected.
    """
    return assembly.sole_acceleration(
        state.sole_velocities[side],
        state.sole_positions[side][2],
        state.sole_rotations[side],
        settings.contact_stiffness,
        settings.contact_damping,
    )


def task_rows(
    state: ModelState, tasks: Sequence[Task], plan: WalkPlan, tick: int
) -> tuple[TaskRows, TaskRows]:
    r"""The tasks' rows stacked per block, with the scale :math:`\sqrt w` of each row.

    The first stack acts on the accelerations, the second on the forces
    (empty without contact).
    """
    blocks: tuple[list[NDArray], ...] = ([], [], [], [])  # matrices, targets, per block
    sizes: tuple[list[tuple[float, int]], list[tuple[float, int]]] = ([], [])
    for task in tasks:
        block = 2 * (task.block == "force")
        matrix, target = task.residual(state, plan, tick)
        blocks[block].append(matrix)
        blocks[block + 1].append(target)
        sizes[block // 2].append((task.weight, len(target)))
    return (
        _stack(blocks[0], blocks[1], sizes[0], state.nv),
        _stack(blocks[2], blocks[3], sizes[1], len(state.contact_jacobian)),
    )


TaskRows = tuple[NDArray, NDArray, NDArray]
"""Stacked task matrices ``(k, columns)``, targets ``(k,)`` and row scales ``(k,)``."""


def _stack(
    matrices: list[NDArray], targets: list[NDArray], sizes: list[tuple[float, int]], columns: int
) -> TaskRows:
    if not matrices or not columns:
        return np.zeros((0, columns)), np.zeros(0), np.zeros(0)
    return np.concatenate(matrices), np.concatenate(targets), _row_scales(tuple(sizes))


@lru_cache(maxsize=64)
def _row_scales(rows: tuple[tuple[float, int], ...]) -> NDArray:
    r""":math:`\sqrt w` repeated over each task's rows (cached: weights and sizes repeat)."""
    scales = np.concatenate([np.full(count, math.sqrt(weight)) for weight, count in rows])
    scales.flags.writeable = False
    return scales


@dataclass(frozen=True)
class QpLayout:
    """Where each quantity sits in the QP of one stance (tick-independent, never written).

    Attributes:
        nv: Number of generalized accelerations.
        stance: Sides in contact.
        stance_indices: Their positions in ``SIDES``.
        dependent: Velocity indices of :math:`\\ddot q_D` (base, stance legs).
        free: Velocity indices of :math:`\\ddot q_F` (swing legs).
        free_joints: Module-order positions of the free joints.
        dependent_joints: Module-order positions of the stance-leg joints.
        dependent_joint_rows: Velocity indices of the stance-leg joints.
        variables: Number of QP variables, ``len(y)``.
        n_free: Number of free joint accelerations at the start of ``y``.
        full_matrix: :math:`[S \\mid x_0]` with its constant rows (free joints,
            forces) filled in.
        inequalities: ``G`` with the friction rows filled in.
        lower: Lower bounds on ``y`` before the joint limits, then ``-1e30``
            for the rows of ``G`` (stacked as DAQP takes them).
        upper: Upper bounds on ``y`` before the joint limits, then room for ``h``.
    """

    nv: int
    stance: tuple[str, ...]
    stance_indices: NDArray
    dependent: NDArray
    free: NDArray
    free_joints: NDArray
    dependent_joints: NDArray
    dependent_joint_rows: NDArray
    variables: int
    n_free: int
    full_matrix: NDArray
    inequalities: NDArray
    lower: NDArray
    upper: NDArray

    @cached_property
    def compiled(self) -> tuple[NDArray, ...]:
        """The arrays in the order of :func:`zmpq.stabilizer.assembly.assemble`."""
        return (
            self.stance_indices,
            self.dependent,
            self.free,
            self.full_matrix,
            self.free_joints,
            self.dependent_joints,
            self.dependent_joint_rows,
            self.inequalities,
            self.lower,
            self.upper,
        )


@lru_cache(maxsize=32)
def qp_layout(
    nv: int,
    stance: tuple[str, ...],
    legs: tuple[tuple[int, ...], tuple[int, ...]],
    mu: float,
    min_normal_force: float,
) -> QpLayout:
    """The layout of the QP for ``stance`` (cached: it depends on no state).

    Args:
        nv: Number of generalized accelerations.
        stance: Sides in contact.
        legs: Velocity indices of the left and the right leg joints.
        mu: Friction coefficient.
        min_normal_force: Least normal force at a corner, in N.
    """
    leg_of = dict(zip(SIDES, legs, strict=True))
    joints = legs[0] + legs[1]
    dependent = list(range(6)) + [i for side in stance for i in leg_of[side]]
    free = [i for side in SIDES if side not in stance for i in leg_of[side]]
    corners = CORNERS_PER_SOLE * len(stance)
    n_free, n = len(free), len(free) + 3 * corners
    full_matrix = np.zeros((nv + 3 * corners, n + 1))  # [S | x0]
    full_matrix[free, np.arange(n_free)] = 1.0
    full_matrix[nv:, n_free:n] = np.eye(3 * corners)
    faces = PYRAMID_FACES * corners
    inequalities = np.zeros((24 + faces + 2 * (len(dependent) - 6), n))
    friction = inequalities[24 : 24 + faces, n_free:].reshape(corners, PYRAMID_FACES, corners, 3)
    friction[np.arange(corners), :, np.arange(corners)] = _pyramid(mu)
    rows = len(inequalities)
    lower = np.concatenate([np.full(n, -UNBOUNDED), np.full(rows, -NO_BOUND)])
    upper = np.concatenate([np.full(n, UNBOUNDED), np.zeros(rows)])
    lower[n_free + 2 : n : 3] = min_normal_force
    indices = {
        "dependent": dependent,
        "free": free,
        "free_joints": [joints.index(i) for i in free],
        "dependent_joints": [joints.index(i) for i in dependent[6:]],
        "dependent_joint_rows": dependent[6:],
    }
    arrays: dict[str, NDArray] = {
        name: np.array(values, dtype=np.int64) for name, values in indices.items()
    }
    arrays.update(
        stance_indices=stance_indices(stance),
        full_matrix=full_matrix,
        inequalities=inequalities,
        lower=lower,
        upper=upper,
    )
    for array in arrays.values():
        array.flags.writeable = False
    return QpLayout(nv=nv, stance=stance, variables=n, n_free=n_free, **arrays)


def _pyramid(mu: float) -> NDArray:
    """Inner friction pyramid ``|fx|, |fy| <= mu/sqrt(2) fz`` as ``A f <= 0``."""
    slope = mu / math.sqrt(2.0)
    return np.array(
        [
            [1.0, 0.0, -slope],
            [-1.0, 0.0, -slope],
            [0.0, 1.0, -slope],
            [0.0, -1.0, -slope],
        ]
    )
