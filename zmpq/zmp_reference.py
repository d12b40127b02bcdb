r"""The ZMP reference of a walk, sampled at the control period.

During single support the reference is a fixed point of the stance sole, its
centre shifted by ``zmp_offset`` (in the sole frame; ``x`` forward, ``y``
towards the other foot), at least ``margin`` inside the sole edges. During
double support it moves on the straight line between the point it leaves and
the point it reaches, at constant speed:

.. math::

    p^{\mathrm{ref}}(t) = (1 - s)\, p_{\mathrm{from}} + s\, p_{\mathrm{to}},
    \qquad s = \frac{t - t_0}{T_{ds}} .

While standing (first and last phases) it sits at the *standing point*, fixed
in the walking frame midway between the feet (by default the ground
projection of the robot's CoM at its reference posture).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from zmpq.exceptions import InvalidParameterError
from zmpq.footsteps import Footstep, FootstepPlan, Phase, walking_frame
from zmpq.support import SupportPolygon
from zmpq.validation import positive, vector

DEFAULT_MARGIN = 0.02
"""Minimum distance between the ZMP reference and the sole edges, in m."""


@dataclass(frozen=True)
class ZmpReference:
    """A ZMP reference sampled at the control period.

    Attributes:
        dt: Control period, in s.
        time: ``(N,)`` tick times, in s.
        zmp: ``(N, 2)`` reference ZMP in the world, in m.
        contact: ``(N,)`` contact phase per tick.
        phase_index: ``(N,)`` index of the footstep-plan phase of each tick.
        margin: Guaranteed distance of the reference to the support edges, in m.
        footsteps: The footstep plan it was made from.
    """

    dt: float
    time: NDArray
    zmp: NDArray
    contact: NDArray
    phase_index: NDArray
    margin: float
    footsteps: FootstepPlan

    def __len__(self) -> int:
        return len(self.time)

    def support_polygon(self, tick: int) -> SupportPolygon:
        """Support polygon of the feet in contact at ``tick``."""
        phase = self.footsteps.phases[int(self.phase_index[tick])]
        sides = ("left", "right") if phase.contact == "double" else (phase.contact,)
        corners = [
            phase.foot(side).corners(self.footsteps.sole_length, self.footsteps.sole_width)
            for side in sides
        ]
        return SupportPolygon.from_points(np.concatenate(corners))

    def support_margins(self, points: ArrayLike) -> NDArray:
        """``(N,)`` signed margin of one point per tick in that tick's polygon, in m."""
        points = np.asarray(points, dtype=float)
        margins = np.empty(len(self))
        for index in np.unique(self.phase_index):
            ticks = np.flatnonzero(self.phase_index == index)
            polygon = self.support_polygon(int(ticks[0]))
            signed = points[ticks] @ polygon.inward_normals.T - polygon.offsets
            margins[ticks] = signed.min(axis=1)
        return margins


def zmp_reference(
    plan: FootstepPlan,
    dt: float,
    margin: float = DEFAULT_MARGIN,
    zmp_offset: ArrayLike = (0.0, 0.0),
    standing_offset: ArrayLike = (0.0, 0.0),
) -> ZmpReference:
    """Sample the ZMP reference of a footstep plan.

    Args:
        plan: Footsteps and contact phases.
        dt: Control period, in s.
        margin: Minimum distance of the reference to the support edges, in m.
        zmp_offset: ``[x, y]`` of the single-support point from the sole
            centre, in the sole frame (``y`` towards the other foot), in m.
        standing_offset: ``[x, y]`` of the standing point from the middle of
            the feet, in the walking frame, in m.

    Raises:
        InvalidParameterError: ``dt <= 0``; ``margin`` negative or wider than
            half the sole; ``zmp_offset`` closer than ``margin`` to an edge;
            the standing point closer than ``margin`` to the support edges.
    """
    dt = positive("dt", dt)
    margin = _check_margin(margin, plan)
    offset = _check_offset(vector("zmp_offset", zmp_offset, 2), margin, plan)
    standing = vector("standing_offset", standing_offset, 2)
    leaving, reaching = _endpoints(plan, offset, standing)
    ticks = plan.phase_ticks(dt)
    counts = np.diff(ticks)
    phase_index = np.repeat(np.arange(len(plan.phases)), counts)
    elapsed = np.arange(ticks[-1]) - ticks[phase_index] + 1.0
    fraction = (elapsed / counts[phase_index])[:, None]
    zmp = leaving[phase_index] + fraction * (reaching - leaving)[phase_index]
    reference = ZmpReference(
        dt, np.arange(ticks[-1]) * dt, zmp, plan.contact(dt), phase_index, margin, plan
    )
    _check_standing(reference)
    return reference


def _check_margin(margin: float, plan: FootstepPlan) -> float:
    value = float(margin)
    half = 0.5 * min(plan.sole_length, plan.sole_width)
    if not (math.isfinite(value) and 0.0 <= value < half):
        raise InvalidParameterError("margin", margin, f"in [0, {half}) m (half the sole)")
    return value


def _check_offset(offset: NDArray, margin: float, plan: FootstepPlan) -> NDArray:
    limits = np.array([plan.sole_length, plan.sole_width]) / 2.0 - margin
    if np.any(np.abs(offset) > limits + 1e-12):
        raise InvalidParameterError(
            "zmp_offset",
            offset.tolist(),
            f"within +-{limits[0]:.4f} m (x) and +-{limits[1]:.4f} m (y) "
            f"to keep the margin of {margin} m",
        )
    return offset


def _standing_point(left: Footstep, right: Footstep, offset: NDArray) -> NDArray:
    x, y, yaw = walking_frame(left, right)
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([x + c * offset[0] - s * offset[1], y + s * offset[0] + c * offset[1]])


def _anchor(phase: Phase, offset: NDArray, standing: NDArray) -> NDArray | None:
    """The fixed ZMP of a standing or single-support phase, ``None`` if moving."""
    if phase.standing:
        return _standing_point(phase.left, phase.right, standing)
    if phase.contact == "double":
        return None
    stance = phase.foot(phase.contact)
    inward = -1.0 if stance.side == "left" else 1.0
    return stance.point([offset[0], inward * offset[1]])


def _endpoints(plan: FootstepPlan, offset: NDArray, standing: NDArray) -> tuple[NDArray, NDArray]:
    """``(P, 2)`` ZMP where each phase starts and ends (equal unless moving)."""
    anchors = [_anchor(phase, offset, standing) for phase in plan.phases]
    first = _standing_point(plan.initial["left"], plan.initial["right"], standing)
    last = _standing_point(plan.final["left"], plan.final["right"], standing)
    leaving, reaching = [], []
    for index, anchor in enumerate(anchors):
        if anchor is not None:
            leaving.append(anchor)
            reaching.append(anchor)
            continue
        before = anchors[index - 1] if index > 0 else None
        after = anchors[index + 1] if index + 1 < len(anchors) else None
        leaving.append(first if before is None else before)
        reaching.append(last if after is None else after)
    return np.array(leaving), np.array(reaching)


def _check_standing(reference: ZmpReference) -> None:
    standing = [i for i, phase in enumerate(reference.footsteps.phases) if phase.standing]
    for index in standing:
        ticks = np.flatnonzero(reference.phase_index == index)
        if len(ticks) == 0:
            continue
        point = reference.zmp[ticks[0]]
        margin = reference.support_polygon(int(ticks[0])).margin(point)
        if margin < reference.margin - 1e-9:
            raise InvalidParameterError(
                "standing_offset",
                point.round(4).tolist(),
                f"a standing ZMP at least {reference.margin} m inside both feet "
                f"(it is {margin:.4f} m inside)",
            )
