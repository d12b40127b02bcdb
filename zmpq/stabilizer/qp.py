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
assembled on :math:`x` and carried to :math:`y` through :math:`S`, plus a
tiny Tikhonov term on :math:`y` that keeps the Hessian positive definite.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import qpsolvers
from numpy.typing import NDArray
from scipy.linalg import lapack

from zmpq.description import SIDES
from zmpq.stabilizer.model_state import Index, ModelState, compact_index
from zmpq.stabilizer.settings import StabilizerSettings
from zmpq.stabilizer.tasks.task import Task
from zmpq.walk_plan import WalkPlan

UNBOUNDED = 1e6
"""Bound used for variables without a limit (tangential forces)."""

REGULARIZATION = 1e-8
"""Tikhonov weight on every QP variable, keeping the Hessian positive definite."""

CORNERS_PER_SOLE = 4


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
    """

    def __init__(
        self,
        cost: tuple[NDArray, NDArray],
        inequalities: tuple[NDArray, NDArray],
        bounds: tuple[NDArray, NDArray],
        full: tuple[NDArray, NDArray],
        contact: tuple[NDArray, NDArray],
        torque: tuple[NDArray, NDArray],
        layout: QpLayout,
    ) -> None:
        super().__init__(*cost, *inequalities, None, None, *bounds)
        self.nv = layout.nv
        self.stance = layout.stance
        self.free_indices = np.arange(layout.nv)[layout.free]
        self.full_matrix, self.full_offset = full
        self.contact_jacobian_transpose, self.corners_in_world = contact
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
    contact = contact_terms(state)
    full = _eliminate(state, contact[0], layout, settings)
    torque = _torque_map(state, contact[0], full, layout)
    limits = joint_acceleration_bounds(state, settings)
    return StabilizerProblem(
        cost=_cost(state, tasks, plan, tick, full, layout),
        inequalities=_inequalities(state, limits, torque, full, layout),
        bounds=_bounds(limits, layout),
        full=(full[:, :-1], full[:, -1]),
        contact=contact,
        torque=torque,
        layout=layout,
    )


@dataclass(frozen=True)
class QpLayout:
    """Where each quantity sits in the QP of one stance (tick-independent, never written).

    Attributes:
        nv: Number of generalized accelerations.
        stance: Sides in contact.
        dependent: Velocity indices of :math:`\\ddot q_D` (base, stance legs).
        free: Velocity indices of :math:`\\ddot q_F` (swing legs).
        free_joints: Module-order positions of the free joints.
        dependent_joints: Module-order positions of the stance-leg joints.
        dependent_joint_rows: Velocity indices of the stance-leg joints.
        dependent_joint_count: Their number, six per stance sole.
        variables: Number of QP variables, ``len(y)``.
        n_free: Number of free joint accelerations at the start of ``y``.
        forces: Number of force variables at the end of ``y``, three per corner.
        full_matrix: :math:`[S \\mid x_0]` with its constant rows (free joints,
            forces) filled in.
        inequalities: ``G`` with the friction rows filled in.
        lower: Lower bounds on ``y`` before the joint limits.
        upper: Upper bounds on ``y`` before the joint limits.
    """

    nv: int
    stance: tuple[str, ...]
    dependent: Index
    free: Index
    free_joints: Index
    dependent_joints: Index
    dependent_joint_rows: Index
    dependent_joint_count: int
    variables: int
    n_free: int
    forces: int
    full_matrix: NDArray
    inequalities: NDArray
    lower: NDArray
    upper: NDArray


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
    inequalities = np.zeros((24 + 4 * corners + 2 * (len(dependent) - 6), n))
    friction = inequalities[24 : 24 + 4 * corners, n_free:].reshape(corners, 4, corners, 3)
    friction[np.arange(corners), :, np.arange(corners)] = _pyramid(mu)
    lower, upper = np.full(n, -UNBOUNDED), np.full(n, UNBOUNDED)
    lower[n_free + 2 :: 3] = min_normal_force
    layout = QpLayout(
        nv=nv,
        stance=stance,
        dependent=compact_index(dependent),
        free=compact_index(free),
        free_joints=compact_index([joints.index(i) for i in free]),
        dependent_joints=compact_index([joints.index(i) for i in dependent[6:]]),
        dependent_joint_rows=compact_index(dependent[6:]),
        dependent_joint_count=len(dependent) - 6,
        variables=n,
        n_free=n_free,
        forces=3 * corners,
        full_matrix=full_matrix,
        inequalities=inequalities,
        lower=lower,
        upper=upper,
    )
    for array in (full_matrix, inequalities, lower, upper):
        array.flags.writeable = False
    return layout


def contact_terms(state: ModelState) -> tuple[NDArray, NDArray]:
    r"""Contact Jacobian transpose :math:`J_c^\top` ``(nv, 12 s)`` and corners ``(4 s, 3)``.

    Column block :math:`k` of :math:`J_c^\top` is the transposed linear
    Jacobian of corner :math:`k` (world axes), so :math:`J_c^\top f` is the
    generalized force of the corner forces.
    """
    return state.contact_jacobian.T, state.contact_corners


def _eliminate(
    state: ModelState, jacobian_t: NDArray, layout: QpLayout, settings: StabilizerSettings
) -> NDArray:
    r"""The map :math:`[S \mid x_0]` with :math:`x = S y + x_0` satisfying every equality."""
    nv, n_free, n = state.nv, layout.n_free, layout.variables
    rows = 6 + 6 * len(state.stance)
    equalities = np.empty((rows, nv))  # E over all accelerations
    right = np.zeros((rows, n + 1))  # [-E_F, -E_f, e]
    equalities[:6] = state.mass_matrix[:6]
    right[:6, n_free:n] = jacobian_t[:6]
    right[:6, n] = -state.nonlinear_effects[:6]
    for i, side in enumerate(state.stance):
        equalities[6 + 6 * i : 12 + 6 * i] = state.sole_jacobians[side]
        right[6 + 6 * i : 12 + 6 * i, n] = (
            stance_sole_acceleration(state, side, settings) - state.sole_drifts[side]
        )
    if n_free:
        right[:, :n_free] = -equalities[:, layout.free]
        equalities = equalities[:, layout.dependent]
    _, _, solved, info = lapack.dgesv(equalities, right)
    if info:
        raise np.linalg.LinAlgError(f"dependent accelerations undetermined (dgesv info {info})")
    full = layout.full_matrix.copy()
    full[layout.dependent] = solved
    return full


def _cost(
    state: ModelState,
    tasks: Sequence[Task],
    plan: WalkPlan,
    tick: int,
    full: NDArray,
    layout: QpLayout,
) -> tuple[NDArray, NDArray]:
    r"""The tasks' costs carried to :math:`y`.

    The rows of the acceleration tasks, scaled by :math:`\sqrt w`, are
    stacked into :math:`(A, b)`; with :math:`X = A S` and :math:`r = A x_0 - b`,

    .. math:: P_y = X^\top X + \epsilon I, \qquad p_y = X^\top r .

    Force tasks act on the last entries of :math:`y`, the forces themselves.
    """
    nv, n, n_free = state.nv, layout.variables, layout.n_free
    residuals = [
        (math.sqrt(task.weight), *task.residual(state, plan, tick))
        for task in tasks
        if task.block == "acceleration"
    ]
    stacked = np.empty((sum(len(target) for _, _, target in residuals), nv))
    targets = np.empty(len(stacked))
    row = 0
    for scale, matrix, target in residuals:
        rows = slice(row, row + len(target))
        np.multiply(matrix, scale, out=stacked[rows])
        np.multiply(target, scale, out=targets[rows])
        row = rows.stop
    projected = stacked.dot(full[:nv])  # [X | A x0]
    projected[:, n] -= targets
    hessian = projected[:, :n].T.dot(projected[:, :n])
    linear = projected[:, :n].T.dot(projected[:, n])
    for task in tasks:
        if task.block == "force" and layout.forces:
            task.add_cost(hessian[n_free:, n_free:], linear[n_free:], state, plan, tick)
    hessian.flat[:: n + 1] += REGULARIZATION
    return hessian, linear


def stance_sole_acceleration(state: ModelState, side: str, settings: StabilizerSettings) -> NDArray:
    r"""Stabilising acceleration :math:`a_s^* = -K_d \nu_s - K_p e_s` of a stance sole.

    The error :math:`e_s` holds the sole height above the ground ``z = 0`` (m)
    and its tilt :math:`e_z \times n` (rad for small angles, :math:`n` the sole
    normal); the horizontal position and the yaw where the foot landed are
    kept, not corrected.
    """
    rotation, stiffness = state.sole_rotations[side], settings.contact_stiffness
    acceleration = -settings.contact_damping * state.sole_velocities[side]
    acceleration[2] -= stiffness * state.sole_positions[side][2]  # height [m]
    acceleration[3] += stiffness * rotation[1, 2]  # tilt: e_z x n = (-n_y, n_x, 0)
    acceleration[4] -= stiffness * rotation[0, 2]
    return acceleration


def _torque_map(
    state: ModelState, jacobian_t: NDArray, full: NDArray, layout: QpLayout
) -> tuple[NDArray, NDArray]:
    r"""Actuated rows :math:`\tau = M_a \ddot q + h_a - (J_c^\top)_a f` as :math:`T y + t`."""
    torque = state.mass_matrix[6:].dot(full[: state.nv])  # [T | t - h_a] before the forces
    torque[:, layout.n_free : layout.variables] -= jacobian_t[6:]
    return torque[:, :-1], torque[:, -1] + state.nonlinear_effects[6:]


def _inequalities(
    state: ModelState,
    limits: tuple[NDArray, NDArray],
    torque_map: tuple[NDArray, NDArray],
    full: NDArray,
    layout: QpLayout,
) -> tuple[NDArray, NDArray]:
    """Torque rows, the layout's friction rows, dependent-joint acceleration rows."""
    torque, bias = torque_map
    limit = state.torque_limits
    matrix = layout.inequalities.copy()
    vector = np.zeros(len(matrix))
    matrix[:12], matrix[12:24] = torque, -torque
    vector[:12], vector[12:24] = limit - bias, limit + bias
    rows = layout.dependent_joint_count
    if rows:
        low, high = limits
        joints = layout.dependent_joints
        dependent = full[layout.dependent_joint_rows, :-1]
        offset = full[layout.dependent_joint_rows, -1]
        matrix[-2 * rows : -rows], matrix[-rows:] = dependent, -dependent
        vector[-2 * rows : -rows], vector[-rows:] = high[joints] - offset, offset - low[joints]
    return matrix, vector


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


def joint_acceleration_bounds(
    state: ModelState, settings: StabilizerSettings
) -> tuple[NDArray, NDArray]:
    r"""Least and largest joint accelerations ``(12,)``, module order, in rad/s^2.

    The joints must not cross their URDF limits over the horizon :math:`T`
    when they coast: :math:`q + \dot q T + \ddot q T^2 / 2 \in [q_{min},
    q_{max}]`, and :math:`|\ddot q| \le` ``max_joint_acceleration``.
    """
    horizon = settings.joint_limit_horizon  # [s]
    coast = state.q[state.joint_q_index] + state.v[state.joint_v_index] * horizon  # [rad]
    scale = 2.0 / horizon**2  # [1/s^2]
    cap = settings.max_joint_acceleration
    low = np.maximum(np.minimum(scale * (state.joint_lower_limits - coast), cap), -cap)
    high = np.maximum(np.minimum(scale * (state.joint_upper_limits - coast), cap), -cap)
    return np.minimum(low, high), np.maximum(low, high)


def _bounds(limits: tuple[NDArray, NDArray], layout: QpLayout) -> tuple[NDArray, NDArray]:
    lower, upper = layout.lower.copy(), layout.upper.copy()
    n_free = layout.n_free
    if n_free:
        low, high = limits
        lower[:n_free], upper[:n_free] = low[layout.free_joints], high[layout.free_joints]
    return lower, upper
