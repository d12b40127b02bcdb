"""Settings of the whole-body QP stabilizer: gains, weights, limits, backend."""

from __future__ import annotations

from dataclasses import dataclass, fields

from zmpq.validation import positive


@dataclass(frozen=True)
class StabilizerSettings:
    """Gains, task weights and limits of the stabilizer, all in SI units.

    A PD gain pair ``(stiffness, damping)`` turns a tracking error into a
    desired acceleration :math:`\\ddot{x}^* = \\ddot{x}_{ref} + K_p e + K_d
    \\dot{e}`; stiffness is in 1/s^2 and damping in 1/s. Task weights are
    dimensionless multipliers of squared acceleration errors (in (m/s^2)^2 or
    (rad/s^2)^2), except ``force_weight`` which multiplies squared forces in N^2.

    Attributes:
        solver: qpsolvers backend name (``"daqp"``, ``"quadprog"``, ``"osqp"``).
        direct_daqp: Call DAQP directly, with the bounds the QP assembly
            already stacked in its layout (the call qpsolvers' wrapper makes,
            giving the same solution, without its per-call conversions);
            ``False`` routes DAQP through ``qpsolvers.solve_problem`` like
            every other backend.
        dcm_gain: Convergence rate :math:`k` of the DCM error, in 1/s.
        com_height_stiffness: CoM height stiffness, in 1/s^2.
        com_height_damping: CoM height damping, in 1/s.
        swing_stiffness: Swing-foot pose stiffness, in 1/s^2.
        swing_damping: Swing-foot pose damping, in 1/s.
        trunk_stiffness: Trunk orientation stiffness, in 1/s^2.
        trunk_damping: Trunk orientation damping, in 1/s.
        posture_stiffness: Joint posture stiffness, in 1/s^2.
        posture_damping: Joint posture damping, in 1/s.
        contact_stiffness: Stance-sole position/tilt stiffness, in 1/s^2.
        contact_damping: Stance-sole velocity damping, in 1/s.
        com_weight: Weight of the CoM task.
        swing_weight: Weight of the swing-foot task.
        trunk_weight: Weight of the trunk orientation task.
        posture_weight: Weight of the posture task.
        force_weight: Weight of the force regularisation, per N^2.
        min_normal_force: Least normal force at each sole corner, in N.
        cop_inset: Distance by which the QP's force corners sit inside the
            sole edges, in m: the commanded CoP keeps at least this margin.
        joint_limit_horizon: Horizon over which joint accelerations must not
            drive a joint past its URDF limit, in s.
        max_joint_acceleration: Bound on joint accelerations, in rad/s^2.
    """

    solver: str = "daqp"
    direct_daqp: bool = True
    dcm_gain: float = 3.0
    com_height_stiffness: float = 100.0
    com_height_damping: float = 20.0
    swing_stiffness: float = 900.0
    swing_damping: float = 60.0
    trunk_stiffness: float = 100.0
    trunk_damping: float = 20.0
    posture_stiffness: float = 10.0
    posture_damping: float = 6.0
    contact_stiffness: float = 100.0
    contact_damping: float = 20.0
    com_weight: float = 10.0
    swing_weight: float = 1.0
    trunk_weight: float = 0.1
    posture_weight: float = 1e-3
    force_weight: float = 1e-7
    min_normal_force: float = 10.0
    cop_inset: float = 0.008
    joint_limit_horizon: float = 0.05
    max_joint_acceleration: float = 1000.0

    def __post_init__(self) -> None:
        for field in fields(self):
            if field.name not in ("solver", "direct_daqp", "cop_inset"):
                positive(field.name, getattr(self, field.name))
        if self.cop_inset < 0.0:
            positive("cop_inset", self.cop_inset)
