r"""Support polygon: the convex hull of the soles in contact, and ZMP margins.

The support polygon of a biped on flat ground is the convex hull of the
corners of the sole rectangles in contact, projected on the ground. The signed
margin of a point :math:`p` is its distance to the polygon boundary, positive
inside and negative outside:

.. math::

    \mathrm{margin}(p) =
    \begin{cases}
        \min_i\, n_i^\top (p - v_i) & p \in P \\
        -\,\mathrm{dist}(p, P) & p \notin P
    \end{cases}

where :math:`v_i` are the vertices (counter-clockwise) and :math:`n_i` the
inward unit normals of the edges.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from zmpq.exceptions import InvalidInputError
from zmpq.validation import matrix, positive, vector

MIN_EDGE_LENGTH = 1e-12
"""Hull vertices closer than this to the previous one are merged, in m."""


def sole_corners(transform_sole_to_world: pin.SE3, length: float, width: float) -> NDArray:
    """Ground projection of the four corners of a sole rectangle.

    Args:
        transform_sole_to_world: Placement of the sole frame (its origin at the
            rectangle's centre, x forward, y left).
        length: Rectangle size along the sole x axis, in m.
        width: Rectangle size along the sole y axis, in m.

    Returns:
        Array ``(4, 2)`` of corner ``[x, y]`` in the world frame, in m.
    """
    half_l = 0.5 * positive("length", length)
    half_w = 0.5 * positive("width", width)
    corners_in_sole = np.array(
        [
            [half_l, half_w, 0.0],
            [-half_l, half_w, 0.0],
            [-half_l, -half_w, 0.0],
            [half_l, -half_w, 0.0],
        ]
    )
    rotation = transform_sole_to_world.rotation
    translation = transform_sole_to_world.translation
    corners_in_world = corners_in_sole @ rotation.T + translation
    return np.ascontiguousarray(corners_in_world[:, :2])


def convex_hull(points: ArrayLike) -> NDArray:
    """Convex hull of 2D points, counter-clockwise, collinear points dropped.

    Andrew's monotone chain; vertices closer than :data:`MIN_EDGE_LENGTH`
    to their predecessor are dropped.

    Args:
        points: Array ``(n, 2)``, in m.

    Returns:
        Array ``(k, 2)`` of hull vertices in counter-clockwise order.
    """
    pts = matrix("points", points, 2)
    order = np.lexsort((pts[:, 1], pts[:, 0]))
    sorted_pts = [tuple(p) for p in pts[order]]

    def half(sequence: Iterable[tuple[float, float]]) -> list[tuple[float, float]]:
        chain: list[tuple[float, float]] = []
        for p in sequence:
            while len(chain) >= 2 and not _turns_left(chain[-2], chain[-1], p):
                chain.pop()
            chain.append(p)
        return chain

    lower = half(sorted_pts)
    upper = half(reversed(sorted_pts))
    hull = np.array(lower[:-1] + upper[:-1])
    gaps = np.linalg.norm(hull - np.roll(hull, 1, axis=0), axis=1)
    return hull[gaps > MIN_EDGE_LENGTH] if len(hull) > 1 else hull


def _turns_left(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> bool:
    """Whether o -> a -> b turns strictly counter-clockwise (exact float sign)."""
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]) > 0.0


@dataclass(frozen=True)
class SupportPolygon:
    """A convex support polygon on the ground.

    Attributes:
        vertices: Array ``(k, 2)`` of vertices, counter-clockwise, in m.
    """

    vertices: NDArray
    _edges: NDArray = field(init=False, repr=False, compare=False)
    _lengths: NDArray = field(init=False, repr=False, compare=False)
    _inward_normals: NDArray = field(init=False, repr=False, compare=False)
    _offsets: NDArray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.vertices.ndim != 2 or self.vertices.shape[0] < 3:
            raise InvalidInputError("vertices", self.vertices, "must hold 3 or more points")
        edges = np.roll(self.vertices, -1, axis=0) - self.vertices
        lengths = np.linalg.norm(edges, axis=1)
        normals = np.stack([-edges[:, 1], edges[:, 0]], axis=1) / lengths[:, None]
        object.__setattr__(self, "_edges", edges)
        object.__setattr__(self, "_lengths", lengths)
        object.__setattr__(self, "_inward_normals", normals)
        object.__setattr__(self, "_offsets", np.einsum("ij,ij->i", normals, self.vertices))

    @classmethod
    def from_points(cls, points: ArrayLike) -> SupportPolygon:
        """Support polygon as the convex hull of ground points (in m)."""
        return cls(convex_hull(points))

    @classmethod
    def from_soles(
        cls,
        transforms_sole_to_world: Iterable[pin.SE3],
        length: float,
        width: float,
    ) -> SupportPolygon:
        """Convex hull of the sole rectangles of the feet in contact.

        Args:
            transforms_sole_to_world: Placements of the soles in contact.
            length: Sole length along its x axis, in m.
            width: Sole width along its y axis, in m.
        """
        corners = [sole_corners(t, length, width) for t in transforms_sole_to_world]
        if not corners:
            raise InvalidInputError("transforms_sole_to_world", [], "needs at least one sole")
        return cls.from_points(np.concatenate(corners))

    @property
    def inward_normals(self) -> NDArray:
        """Unit inward normal of each edge ``i`` (from vertex i to i+1)."""
        return self._inward_normals

    @property
    def offsets(self) -> NDArray:
        """Edge offsets ``b`` such that the polygon is ``{p : N p >= b}``, in m."""
        return self._offsets

    @property
    def centroid(self) -> NDArray:
        """Area centroid of the polygon, in m."""
        x, y = self.vertices[:, 0], self.vertices[:, 1]
        xn, yn = np.roll(x, -1), np.roll(y, -1)
        cross = x * yn - xn * y
        area = 0.5 * cross.sum()
        cx = ((x + xn) * cross).sum() / (6.0 * area)
        cy = ((y + yn) * cross).sum() / (6.0 * area)
        return np.array([cx, cy])

    @property
    def area(self) -> float:
        """Area of the polygon, in m^2."""
        x, y = self.vertices[:, 0], self.vertices[:, 1]
        return float(0.5 * (x * np.roll(y, -1) - np.roll(x, -1) * y).sum())

    def contains(self, point: ArrayLike, tolerance: float = 0.0) -> bool:
        """Whether a ground point lies in the polygon (boundary included).

        Args:
            point: ``[x, y]``, in m.
            tolerance: Accept points up to this distance outside, in m.
        """
        return self.margin(point) >= -tolerance

    def margin(self, point: ArrayLike) -> float:
        """Signed distance from a point to the polygon boundary, in m.

        Positive inside, zero on the boundary, negative outside (minus the
        Euclidean distance to the polygon).
        """
        p = vector("point", point, 2)
        signed = self._inward_normals @ p - self._offsets
        inside = float(signed.min())
        if inside >= 0.0:
            return inside
        return -self._distance_outside(p)

    def exit_distance(self, point: ArrayLike, direction: ArrayLike) -> float:
        r"""Distance from an inside point to the boundary along a direction, in m.

        .. math::

            d = \min_{i : n_i^\top u < 0} \frac{n_i^\top p - b_i}{-n_i^\top u}

        for the unit direction :math:`u` and the half-planes
        :math:`n_i^\top p \ge b_i` of the polygon.

        Raises:
            InvalidInputError: The point is outside or the direction is zero.
        """
        p = vector("point", point, 2)
        u = vector("direction", direction, 2)
        norm = float(np.hypot(u[0], u[1]))
        if norm == 0.0:
            raise InvalidInputError("direction", direction, "must be non-zero")
        if self.margin(p) < 0.0:
            raise InvalidInputError("point", point, "must lie inside the polygon")
        u = u / norm
        rates = self._inward_normals @ u  # [1] how fast each edge comes closer
        slack = self._inward_normals @ p - self._offsets  # [m]
        leaving = rates < 0.0
        return float((slack[leaving] / -rates[leaving]).min())

    def margins(self, points: ArrayLike) -> NDArray:
        """Vectorised :meth:`margin` for an array ``(n, 2)`` of points, in m."""
        return np.array([self.margin(p) for p in matrix("points", points, 2)])

    def _distance_outside(self, p: NDArray) -> float:
        rel = p - self.vertices
        t = np.einsum("ij,ij->i", rel, self._edges) / self._lengths**2
        t = np.clip(t, 0.0, 1.0)
        nearest = self.vertices + t[:, None] * self._edges
        return float(np.sqrt(((p - nearest) ** 2).sum(axis=1).min()))
