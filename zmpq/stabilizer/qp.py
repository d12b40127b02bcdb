r"""Build the stabilizer's inverse-dynamics QP as a :class:`qpsolvers.Problem`.

Variables :math:`x = (\ddot q, f)`: the ``nv = 18`` generalized accelerations
and the forces :math:`f_k \in \mathbb{R}^3` (world axes) at the four corners
of every stance sole, 42 variables in double support and 30 in single support.
A corner force :math:`f_k` at :math:`p_k = p_s + r_k` acts on the sole frame
:math:`s` as the wrench :math:`(f_k, r_k \times f_k)`, so the generalized
contact force is :math:`J_c^\top f` with :math:`J_c^\top = \sum_s J_s^\top
G_s`, :math:`J_s` the ``LOCAL_WORLD_ALIGNED`` sole Jacobian.

Equality constraints:

.. math::

    M_u \ddot q + h_u = (J_c^\top)_u f
    \quad \text{(floating base, 6 rows)}, \qquad
    J_s \ddot q + \dot J_s \dot q = a_s^*
    \quad \text{(each stance sole, 6 rows)},

with :math:`a_s^* = -K_d \nu_s - K_p e_s` damping the sole velocity
:math:`\nu_s` and correcting its height and tilt error :math:`e_s`.

Inequality constraints: inner linearised friction pyramids
:math:`|f_{k,x}|, |f_{k,y}| \le (\mu/\sqrt 2) f_{k,z}`; unilateral contact
:math:`f_{k,z} \ge f_{min}`; torque limits :math:`|\tau| \le \tau_{max}` on
:math:`\tau = M_a \ddot q + h_a - (J_c^\top)_a f`; joint accelerations that
keep :math:`q + \dot q T + \ddot q T^2 / 2` inside the URDF limits over the
horizon :math:`T`. Since every corner lies in its sole (inset by
``cop_inset``) and pushes, the ZMP is a convex combination of corners: it
lies in the support polygon by construction.

Cost: the sum of the tasks' :math:`\tfrac{w}{2}\lVert A x_B - b\rVert^2`
plus a tiny Tikhonov term that keeps the Hessian positive definite.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import qpsolvers
from numpy.typing import NDArray

from zmpq.stabilizer.model_state import ModelState
from zmpq.stabilizer.settings import StabilizerSettings
from zmpq.stabilizer.tasks.task import Task
from zmpq.walk_plan import WalkPlan

UNBOUNDED = 1e6
"""Bound used for variables without a limit (base accelerations, tangential forces)."""

REGULARIZATION = 1e-8
"""Tikhonov weight on every variable, keeping the Hessian positive definite."""

CORNERS_PER_SOLE = 4


class StabilizerProblem(qpsolvers.Problem):
    r"""The stabilizer QP plus what is needed to read its solution.

    A :class:`qpsolvers.Problem` (``P, q, G, h, A, b, lb, ub``) with:

    Attributes:
        nv: Number of acceleration variables.
        stance: Sides whose corner forces follow the accelerations in ``x``.
        corners_in_world: ``(4 * len(stance), 3)`` corner positions, in m.
        torque_matrix: ``(12, n)`` map :math:`T` with :math:`\tau = T x + t`.
        torque_offset: ``(12,)`` offset :math:`t`, in N m.
        contact_jacobian_transpose: ``(nv, 3 * corners)`` :math:`J_c^\top`.
    """

    def __init__(
        self,
        cost: tuple[NDArray, NDArray],
        equalities: tuple[NDArray, NDArray],
        inequalities: tuple[NDArray, NDArray],
        bounds: tuple[NDArray, NDArray],
        contact: tuple[NDArray, NDArray],
        torque: tuple[NDArray, NDArray],
        stance: tuple[str, ...],
        nv: int,
    ) -> None:
        super().__init__(*cost, *inequalities, *equalities, *bounds)
        self.nv = nv
        self.stance = stance
        self.contact_jacobian_transpose, self.corners_in_world = contact
        self.torque_matrix, self.torque_offset = torque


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
    """
    nv = state.nv
    template = _template(nv, len(state.stance), state.biped.friction, settings.min_normal_force)
    contact = contact_terms(state)
    torque = _torque_map(state, contact[0])
    return StabilizerProblem(
        cost=_cost(state, tasks, plan, tick, template.hessian.copy()),
        equalities=_equalities(state, contact[0], settings),
        inequalities=_inequalities(state, torque, template.inequalities.copy()),
        bounds=_bounds(state, settings, template.lower.copy(), template.upper.copy()),
        contact=contact,
        torque=torque,
        stance=state.stance,
        nv=nv,
    )


@dataclass(frozen=True)
class _Template:
    """The tick-independent parts of a QP layout (copied, never written)."""

    hessian: NDArray
    inequalities: NDArray
    lower: NDArray
    upper: NDArray


@lru_cache(maxsize=16)
def _template(nv: int, sides: int, mu: float, min_normal_force: float) -> _Template:
    corners = CORNERS_PER_SOLE * sides
    n = nv + 3 * corners
    hessian = np.diag(np.full(n, REGULARIZATION))
    inequalities = np.zeros((24 + 4 * corners, n))
    friction = inequalities[24:, nv:].reshape(corners, 4, corners, 3)
    friction[np.arange(corners), :, np.arange(corners)] = _pyramid(mu)
    lower, upper = np.full(n, -UNBOUNDED), np.full(n, UNBOUNDED)
    lower[nv + 2 :: 3] = min_normal_force
    for array in (hessian, inequalities, lower, upper):
        array.flags.writeable = False
    return _Template(hessian, inequalities, lower, upper)


def contact_terms(state: ModelState) -> tuple[NDArray, NDArray]:
    r"""Contact Jacobian transpose :math:`J_c^\top` ``(nv, 12 s)`` and corners ``(4 s, 3)``.

    Column block :math:`k` of :math:`J_c^\top` is the transposed linear
    Jacobian of corner :math:`k` (world axes), so :math:`J_c^\top f` is the
    generalized force of the corner forces.
    """
    if not state.stance:
        return np.zeros((state.nv, 0)), np.zeros((0, 3))
    jacobian = np.vstack([state.corner_jacobians[side] for side in state.stance])
    corners = np.vstack([state.corner_positions[side] for side in state.stance])
    return jacobian.T, corners


def _cost(
    state: ModelState, tasks: Sequence[Task], plan: WalkPlan, tick: int, hessian: NDArray
) -> tuple[NDArray, NDArray]:
    n, nv = len(hessian), state.nv
    linear = np.zeros(n)
    blocks = {
        "acceleration": (hessian[:nv, :nv], linear[:nv]),
        "force": (hessian[nv:, nv:], linear[nv:]),
    }
    for task in tasks:
        if task.block == "acceleration" or n > nv:
            task.add_cost(*blocks[task.block], state, plan, tick)
    return hessian, linear


def _equalities(
    state: ModelState, jacobian_t: NDArray, settings: StabilizerSettings
) -> tuple[NDArray, NDArray]:
    nv, nf = state.nv, jacobian_t.shape[1]
    matrix = np.zeros((6 + 6 * len(state.stance), nv + nf))
    vector = np.empty(matrix.shape[0])
    matrix[:6, :nv] = state.mass_matrix[:6]
    matrix[:6, nv:] = -jacobian_t[:6]
    vector[:6] = -state.nonlinear_effects[:6]
    for i, side in enumerate(state.stance):
        rows = slice(6 + 6 * i, 12 + 6 * i)
        matrix[rows, :nv] = state.sole_jacobians[side]
        vector[rows] = stance_sole_acceleration(state, side, settings) - state.sole_drifts[side]
    return matrix, vector


def stance_sole_acceleration(state: ModelState, side: str, settings: StabilizerSettings) -> NDArray:
    r"""Stabilising acceleration :math:`a_s^* = -K_d \nu_s - K_p e_s` of a stance sole.

    The error :math:`e_s` holds the sole height above the ground ``z = 0`` (m)
    and its tilt :math:`e_z \times n` (rad for small angles, :math:`n` the sole
    normal); the horizontal position and the yaw where the foot landed are
    kept, not corrected.
    """
    normal = state.sole_rotations[side][:, 2]
    error = np.array([0.0, 0.0, state.sole_positions[side][2], -normal[1], normal[0], 0.0])
    velocity = state.sole_velocities[side]
    return -settings.contact_damping * velocity - settings.contact_stiffness * error


def _torque_map(state: ModelState, jacobian_t: NDArray) -> tuple[NDArray, NDArray]:
    r"""Actuated rows :math:`\tau = [M_a, -(J_c^\top)_a] x + h_a` of the dynamics."""
    matrix = np.hstack([state.mass_matrix[6:], -jacobian_t[6:]])
    return matrix, state.nonlinear_effects[6:].copy()


def _inequalities(
    state: ModelState, torque_map: tuple[NDArray, NDArray], matrix: NDArray
) -> tuple[NDArray, NDArray]:
    torque, bias = torque_map
    limit = state.torque_limits
    matrix[:12], matrix[12:24] = torque, -torque
    vector = np.zeros(len(matrix))
    vector[:12], vector[12:24] = limit - bias, limit + bias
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


def _bounds(
    state: ModelState, settings: StabilizerSettings, lower: NDArray, upper: NDArray
) -> tuple[NDArray, NDArray]:
    q_idx, v_idx = state.biped.joint_q_indices, state.biped.joint_v_indices
    horizon = settings.joint_limit_horizon  # [s]
    coast = state.q[q_idx] + state.v[v_idx] * horizon  # [rad]
    scale = 2.0 / horizon**2  # [1/s^2]
    cap = settings.max_joint_acceleration
    low = np.clip(scale * (state.joint_lower_limits - coast), -cap, cap)
    high = np.clip(scale * (state.joint_upper_limits - coast), -cap, cap)
    lower[v_idx], upper[v_idx] = np.minimum(low, high), np.maximum(low, high)
    return lower, upper
