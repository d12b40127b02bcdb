r"""Gait offsets: the small interface through which a layer above adjusts the stabilizer.

A :class:`GaitOffsets` holds one angle per leg joint (module order, in rad) and
the CoM displacement that this change of posture implies when the stance soles
stay where they are. Applying it to a :class:`~zmpq.stabilizer.stabilizer.Stabilizer`
(:meth:`~zmpq.stabilizer.stabilizer.Stabilizer.set_gait_offsets`)

* adds the angles to the posture task's reference, and
* shifts the CoM task's target by the implied CoM displacement.

Without the second part the CoM task, whose weight is much larger than the
posture task's, would cancel any joint offset. With it a backward ankle-pitch
offset leans the robot back and moves its CoM, hence its ZMP, back (ankle
strategy). The QP keeps all its hard constraints, so a bad offset can cost
support margin but never makes the QP infeasible.

The implied displacement is first order. With the tangent displacement
:math:`\Delta q = [\Delta_b; \delta\theta]` (floating base, then joints), the
stance soles stay fixed when :math:`J_{s,b} \Delta_b + J_{s,j} \delta\theta = 0`;
the base displacement is its least-squares solution and the CoM moves by

.. math::

    \Delta_b = -J_{s,b}^{+} J_{s,j}\, \delta\theta, \qquad
    \Delta c = J_c \Delta q,

with :math:`J_s` the stacked 6D Jacobians of the stance soles and :math:`J_c`
the CoM Jacobian, evaluated at a nominal configuration (the reference
posture by default).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from zmpq.biped import Biped
from zmpq.exceptions import UnknownChoiceError
from zmpq.validation import vector

STANCE_SIDES = ("left", "right")
"""Soles that can be in stance."""


def com_shift_jacobian(
    biped: Biped, stance: tuple[str, ...] = STANCE_SIDES, q: ArrayLike | None = None
) -> NDArray[np.float64]:
    r"""Matrix :math:`A` with :math:`\Delta c = A\,\delta\theta`, shape ``(3, 12)``, in m/rad.

    Columns follow the module order of ``biped.joint_names``.

    Args:
        biped: Robot model.
        stance: Soles held fixed, e.g. ``("left", "right")``; at least one.
        q: Nominal configuration ``(nq,)`` (default: the reference posture).
    """
    if not stance or any(side not in STANCE_SIDES for side in stance):
        raise UnknownChoiceError("stance sides", stance, STANCE_SIDES)
    model, data = biped.model, biped.model.createData()
    configuration = biped.reference_configuration() if q is None else vector("q", q, biped.nq)
    pin.computeJointJacobians(model, data, configuration)
    pin.updateFramePlacements(model, data)
    soles = np.vstack(
        [
            pin.getFrameJacobian(model, data, biped.sole_frame_ids[side], pin.LOCAL)
            for side in stance
        ]
    )
    joints = list(biped.joint_v_indices)
    base_of_joints = -np.linalg.pinv(soles[:, :6]) @ soles[:, joints]  # [m or rad / rad]
    tangent = np.zeros((biped.nv, len(joints)))
    tangent[:6] = base_of_joints
    tangent[joints, np.arange(len(joints))] = 1.0
    com_jacobian = pin.jacobianCenterOfMass(model, data, configuration)
    return np.asarray(com_jacobian @ tangent)


@dataclass(frozen=True)
class GaitOffsets:
    """Joint-angle offsets of the gait and the CoM displacement they imply.

    Build it with :meth:`from_angles` (which computes the CoM displacement)
    or :meth:`zeros`.

    Attributes:
        angles: Offset of each leg joint, in rad, module order ``(12,)``.
        com_shift_in_world: CoM displacement implied by ``angles`` with the
            stance soles fixed, in m ``(3,)``.
    """

    angles: NDArray[np.float64] = field(default_factory=lambda: np.zeros(12))
    com_shift_in_world: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))

    def __post_init__(self) -> None:
        object.__setattr__(self, "angles", vector("angles", self.angles, 12).copy())
        object.__setattr__(
            self,
            "com_shift_in_world",
            vector("com_shift_in_world", self.com_shift_in_world, 3).copy(),
        )
        self.angles.flags.writeable = False
        self.com_shift_in_world.flags.writeable = False

    @classmethod
    def zeros(cls) -> GaitOffsets:
        """No offset: the stabilizer tracks its plan unchanged."""
        return cls()

    @classmethod
    def from_angles(
        cls,
        biped: Biped,
        angles: ArrayLike,
        stance: tuple[str, ...] = STANCE_SIDES,
        shift_jacobian: NDArray | None = None,
    ) -> GaitOffsets:
        """Offsets ``angles`` (rad, module order) with their implied CoM shift.

        Args:
            biped: Robot model.
            angles: Offset of each leg joint, in rad ``(12,)``.
            stance: Soles held fixed.
            shift_jacobian: A precomputed :func:`com_shift_jacobian` (saves
                the model evaluation when offsets change often).
        """
        values = vector("angles", angles, 12)
        jacobian = com_shift_jacobian(biped, stance) if shift_jacobian is None else shift_jacobian
        return cls(values, jacobian @ values)

    @classmethod
    def from_mapping(
        cls, biped: Biped, angles: dict[str, float], stance: tuple[str, ...] = STANCE_SIDES
    ) -> GaitOffsets:
        """Offsets given by module name (rad); joints not named get zero.

        Raises:
            UnknownChoiceError: A name is not one of ``biped.module_names``.
        """
        values = np.zeros(12)
        for name, angle in angles.items():
            if name not in biped.module_names:
                raise UnknownChoiceError("module name", name, biped.module_names)
            values[biped.module_names.index(name)] = angle
        return cls.from_angles(biped, values, stance)
