"""Support polygon: hand-checked cases and properties against other libraries."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from matplotlib.path import Path as MplPath
from scipy.spatial import ConvexHull

from zmpq.biped import Biped
from zmpq.exceptions import InvalidInputError
from zmpq.support import SupportPolygon, convex_hull, sole_corners


def sole(x: float, y: float, yaw: float = 0.0) -> pin.SE3:
    return pin.SE3(pin.utils.rotate("z", yaw), np.array([x, y, 0.0]))


def test_single_rectangle_margins() -> None:
    polygon = SupportPolygon.from_soles([sole(0, 0)], length=0.2, width=0.1)
    assert polygon.margin([0.0, 0.0]) == pytest.approx(0.05)
    assert polygon.margin([0.09, 0.0]) == pytest.approx(0.01)
    assert polygon.margin([0.2, 0.0]) == pytest.approx(-0.1)
    assert polygon.margin([0.2, 0.1]) == pytest.approx(-np.hypot(0.1, 0.05))
    assert polygon.area == pytest.approx(0.02)
    assert polygon.contains([0.1, 0.05])
    assert not polygon.contains([0.1001, 0.0])


def test_double_support_hull() -> None:
    polygon = SupportPolygon.from_soles([sole(0, 0.1), sole(0, -0.1)], length=0.2, width=0.1)
    assert len(polygon.vertices) == 4
    assert polygon.area == pytest.approx(0.2 * 0.3)
    assert polygon.margin([0.0, 0.0]) == pytest.approx(0.1)
    assert polygon.margin([0.0, 0.14]) == pytest.approx(0.01)


def test_rotated_foot() -> None:
    polygon = SupportPolygon.from_soles([sole(0, 0, np.pi / 2)], length=0.2, width=0.1)
    assert polygon.margin([0.07, 0.0]) == pytest.approx(-0.02)
    assert polygon.margin([0.0, 0.09]) == pytest.approx(0.01)
    yawed = SupportPolygon.from_soles([sole(1.0, 2.0, np.pi / 4)], length=0.2, width=0.2)
    corner = np.array([1.0, 2.0]) + 0.1 * np.sqrt(2) * np.array([1.0, 0.0])
    assert yawed.margin(corner) == pytest.approx(0.0, abs=1e-12)


def test_staggered_feet_hull_has_six_vertices() -> None:
    polygon = SupportPolygon.from_soles([sole(0.1, 0.1), sole(-0.1, -0.1)], 0.2, 0.1)
    assert len(polygon.vertices) == 6
    hull = ConvexHull(
        np.concatenate([sole_corners(s, 0.2, 0.1) for s in (sole(0.1, 0.1), sole(-0.1, -0.1))])
    )
    assert polygon.area == pytest.approx(hull.volume)


def test_biped_support_polygon(talos: Biped) -> None:
    q = talos.reference_configuration()
    double = talos.support_polygon(q)
    left = talos.support_polygon(q, ("left",))
    assert left.area == pytest.approx(0.205 * 0.122, rel=1e-4)  # soles tilt 2 mrad
    assert double.area > 2 * left.area
    np.testing.assert_allclose(
        left.centroid, talos.sole_placement(q, "left").translation[:2], atol=1e-12
    )


points_2d = st.lists(
    st.tuples(st.floats(-1, 1, allow_nan=False), st.floats(-1, 1, allow_nan=False)),
    min_size=3,
    max_size=12,
)


def hull_or_none(points: list[tuple[float, float]]) -> SupportPolygon | None:
    array = np.array(points)
    try:
        if ConvexHull(array).volume < 1e-3:
            return None
    except Exception:  # degenerate input rejected by qhull
        return None
    return SupportPolygon.from_points(array)


@settings(max_examples=200, deadline=None)
@given(points_2d, st.tuples(st.floats(-1.5, 1.5), st.floats(-1.5, 1.5)))
def test_margin_sign_matches_matplotlib(
    points: list[tuple[float, float]], probe: tuple[float, float]
) -> None:
    polygon = hull_or_none(points)
    if polygon is None:
        return
    margin = polygon.margin(probe)
    if abs(margin) < 1e-9:
        return
    inside = MplPath(polygon.vertices).contains_point(probe)
    assert inside == (margin > 0)


@settings(max_examples=200, deadline=None)
@given(points_2d)
def test_hull_matches_scipy(points: list[tuple[float, float]]) -> None:
    polygon = hull_or_none(points)
    if polygon is None:
        return
    hull = ConvexHull(np.array(points))
    assert polygon.area == pytest.approx(hull.volume, rel=1e-9)
    assert polygon.area > 0  # counter-clockwise
    for vertex in polygon.vertices:
        assert polygon.margin(vertex) == pytest.approx(0.0, abs=1e-12)


@settings(max_examples=200, deadline=None)
@given(
    points_2d,
    st.tuples(st.floats(-1.5, 1.5), st.floats(-1.5, 1.5)),
    st.tuples(st.floats(-1.5, 1.5), st.floats(-1.5, 1.5)),
)
def test_margin_is_concave_and_lipschitz(
    points: list[tuple[float, float]], a: tuple[float, float], b: tuple[float, float]
) -> None:
    polygon = hull_or_none(points)
    if polygon is None:
        return
    pa, pb = np.array(a), np.array(b)
    ma, mb = polygon.margin(pa), polygon.margin(pb)
    assert abs(ma - mb) <= np.linalg.norm(pa - pb) + 1e-12
    if ma >= 0 and mb >= 0:  # convexity: the segment between inside points is inside
        assert polygon.margin(0.5 * (pa + pb)) >= 0.5 * (ma + mb) - 1e-12


def test_bad_inputs() -> None:
    with pytest.raises(InvalidInputError, match="3 or more points"):
        SupportPolygon(np.zeros((2, 2)))
    polygon = SupportPolygon.from_soles([sole(0, 0)], 0.2, 0.1)
    with pytest.raises(InvalidInputError, match="`point` must hold only finite numbers"):
        polygon.margin([np.nan, 0.0])
    with pytest.raises(InvalidInputError, match=r"`point` must have shape \(2,\)"):
        polygon.margin([0.0, 0.0, 0.0])
    with pytest.raises(InvalidInputError, match="needs at least one sole"):
        SupportPolygon.from_soles([], 0.2, 0.1)
    with pytest.raises(InvalidInputError, match=r"shape \(n, 2\)"):
        convex_hull(np.zeros((3, 3)))


def test_exit_distance_of_a_rectangle() -> None:
    polygon = SupportPolygon.from_soles([sole(0, 0)], length=0.2, width=0.1)
    assert polygon.exit_distance([0.0, 0.0], [1.0, 0.0]) == pytest.approx(0.1)
    assert polygon.exit_distance([0.02, 0.01], [0.0, -3.0]) == pytest.approx(0.06)
    assert polygon.exit_distance([0.0, 0.0], [1.0, 1.0]) == pytest.approx(0.05 * np.sqrt(2))
    with pytest.raises(InvalidInputError, match="must lie inside"):
        polygon.exit_distance([0.3, 0.0], [1.0, 0.0])
    with pytest.raises(InvalidInputError, match="must be non-zero"):
        polygon.exit_distance([0.0, 0.0], [0.0, 0.0])


@settings(max_examples=100, deadline=None)
@given(points_2d, st.floats(0, 2 * np.pi))
def test_exit_distance_lands_on_the_boundary(
    points: list[tuple[float, float]], angle: float
) -> None:
    polygon = hull_or_none(points)
    if polygon is None:
        return
    centre = polygon.centroid
    direction = np.array([np.cos(angle), np.sin(angle)])
    exit_point = centre + polygon.exit_distance(centre, direction) * direction
    assert polygon.margin(exit_point) == pytest.approx(0.0, abs=1e-9)
