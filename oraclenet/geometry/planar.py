"""Batched collision of planar links (rectangles or capsules in the plane z = 0) with obstacles.

A grid oracle needs the occupancy of millions of arm configurations, and FCL answers one query per
Python call: a 40⁴ grid of a 4-link arm would take many minutes. Where every obstacle crosses the
arm's plane as a prism or a vertical cylinder (their cross-section does not change across the arm's
thickness), the same answer is exact in 2D, and numpy gives it for thousands of configurations per
call. `oraclenet.collision.footprint` says whether a scene qualifies; FCL stays the reference (tests compare the two).

Obstacles become convex polygons (boxes, and each convex piece of a polygon obstacle) and circles
(vertical cylinders, and spheres centred on the plane).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

__all__ = ["Footprint", "assemble_footprint", "links_hit", "rectangle_hits", "segments_hit"]


@dataclass(frozen=True)
class Footprint:
    """Obstacles where they cross the plane: convex polygons padded to a common vertex count (the
    last vertex repeated: a zero-length edge neither separates nor touches), and circles."""

    vertices: Array  # (P, K, 2), counter-clockwise
    normals: Array  # (P, K, 2), outward edge normals (zero for padding edges)
    extents: Array  # (P, K, 2): min and max of each polygon's projection on each of its normals
    circles: Array  # (C, 3): centre x, y and radius

    @property
    def is_empty(self) -> bool:
        return len(self.vertices) == 0 and len(self.circles) == 0

    @cached_property
    def polygon_bounds(self) -> tuple[Array, Array]:
        """(lo, hi), each (P, 2): every polygon's axis-aligned bounding box."""
        return self.vertices.min(axis=1), self.vertices.max(axis=1)

    @cached_property
    def polygon_rows(self) -> list[_PolygonRow]:
        """The polygons as plain floats, for checks of one configuration (`rectangle_hits`)."""
        rows = []
        lo, hi = (b.tolist() for b in self.polygon_bounds)
        for v, n, e, (lox, loy), (hix, hiy) in zip(
            self.vertices.tolist(), self.normals.tolist(), self.extents.tolist(), lo, hi
        ):
            axes = tuple((nx, ny, a, b) for (nx, ny), (a, b) in zip(n, e) if nx or ny)
            rows.append((lox, loy, hix, hiy, tuple((x, y) for x, y in v), axes))
        return rows

    @cached_property
    def circle_rows(self) -> list[tuple[float, float, float]]:
        return [(x, y, r) for x, y, r in self.circles.tolist()]


# lo x, lo y, hi x, hi y, the vertices, and each edge's normal with the polygon's extent along it
_Vertices = tuple[tuple[float, float], ...]
_PolygonRow = tuple[float, float, float, float, _Vertices, tuple[tuple[float, float, float, float], ...]]


def assemble_footprint(polygons: list[Array], circles: list[tuple[float, float, float]]) -> Footprint:
    k = max((len(p) for p in polygons), default=3)
    vertices = np.zeros((len(polygons), k, 2))
    normals = np.zeros((len(polygons), k, 2))
    for i, p in enumerate(polygons):
        if _signed_area(p) < 0:
            p = p[::-1]
        vertices[i, : len(p)] = p
        vertices[i, len(p) :] = p[-1]
        edges = np.roll(vertices[i], -1, axis=0) - vertices[i]
        outward = np.stack([edges[:, 1], -edges[:, 0]], axis=1)
        norm = np.linalg.norm(outward, axis=1, keepdims=True)
        normals[i] = np.divide(outward, norm, out=np.zeros_like(outward), where=norm > 1e-12)
    projections = np.einsum("pkd,pjd->pkj", normals, vertices)  # polygon p on its own normal k
    extents = np.stack([projections.min(axis=2), projections.max(axis=2)], axis=-1)
    return Footprint(vertices, normals, extents, np.asarray(circles, dtype=np.float64).reshape(-1, 3))


def _signed_area(p: Array) -> float:
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def links_hit(
    fp: Footprint,
    centres: Array,
    angles: Array,
    half_lengths: Array,
    half_widths: Array,
    capsule: bool,
) -> NDArray[np.bool_]:
    """(n,) whether any of the n × L links touches an obstacle. `centres` (n, L, 2) and `angles`
    (n, L) place each link; a box link is a rectangle of half sizes (half_length, half_width), a
    capsule link a segment of half length half_length swept by a disc of radius half_width.
    `half_lengths` is (L,), or (n, L) where every row's links differ.

    Most links are nowhere near most obstacles: their bounding boxes apart decide those pairs, and
    the exact tests run only on the pairs whose boxes overlap (a few in ten on the built-in arms)."""
    n, links = angles.shape
    cos, sin = np.cos(angles).ravel(), np.sin(angles).ravel()
    a = np.broadcast_to(half_lengths, (n, links)).ravel()
    b = np.broadcast_to(half_widths, (n, links)).ravel()
    cx, cy = centres[..., 0].ravel(), centres[..., 1].ravel()
    ac, as_ = a * np.abs(cos), a * np.abs(sin)
    if capsule:
        ex, ey = ac + b, as_ + b
    else:
        ex, ey = ac + b * np.abs(sin), as_ + b * np.abs(cos)
    ex, ey = ex + _BOX_PAD, ey + _BOX_PAD
    hit = np.zeros(n * links, dtype=bool)
    link = _Links(cx, cy, cos, sin, a, b)
    if len(fp.vertices):
        li, pi = _overlapping(cx, cy, ex, ey, *fp.polygon_bounds)
        if li.size:
            near = (_capsules_near_polygons if capsule else _rectangles_overlap_polygons)(fp, link.take(li), pi)
            hit[li[near]] = True
    if len(fp.circles):
        c = fp.circles
        li, ci = _overlapping(cx, cy, ex, ey, c[:, :2] - c[:, 2:], c[:, :2] + c[:, 2:])
        if li.size:
            hit[li[_links_near_circles(c[ci], link.take(li), capsule)]] = True
    result: NDArray[np.bool_] = np.any(hit.reshape(n, links), axis=1)
    return result


# Bounding boxes are padded by this much so that rounding never calls apart a pair the exact test
# calls touching (the exact tests decide every pair whose padded boxes overlap).
_BOX_PAD = 1e-9


@dataclass(frozen=True)
class _Links:
    """Flat per-link arrays: centre, direction (cos, sin), half length and half width."""

    cx: Array
    cy: Array
    cos: Array
    sin: Array
    a: Array
    b: Array

    def take(self, i: NDArray[np.intp]) -> _Links:
        return _Links(self.cx[i], self.cy[i], self.cos[i], self.sin[i], self.a[i], self.b[i])


def _overlapping(
    cx: Array, cy: Array, ex: Array, ey: Array, lo: Array, hi: Array
) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Indices (link, obstacle) of every pair whose bounding boxes overlap."""
    over = (cx[:, None] - ex[:, None] <= hi[None, :, 0]) & (cx[:, None] + ex[:, None] >= lo[None, :, 0])
    over &= (cy[:, None] - ey[:, None] <= hi[None, :, 1]) & (cy[:, None] + ey[:, None] >= lo[None, :, 1])
    li, oi = np.nonzero(over)
    return li, oi


def _rectangles_overlap_polygons(fp: Footprint, k: _Links, pi: NDArray[np.intp]) -> NDArray[np.bool_]:
    """Separating axis test of each link with its polygon: the rectangle's two axes and every polygon
    edge normal. One row per (link, polygon) pair."""
    V, N, E = fp.vertices[pi], fp.normals[pi], fp.extents[pi]  # (m, K, 2)
    vx, vy = V[..., 0], V[..., 1]
    cos, sin = k.cos[:, None], k.sin[:, None]
    pu = vx * cos + vy * sin  # the polygon on the link's axis
    cu = (k.cx * k.cos + k.cy * k.sin)[:, None]
    a, b = k.a[:, None], k.b[:, None]
    separated = (pu.max(axis=1, keepdims=True) < cu - a) | (pu.min(axis=1, keepdims=True) > cu + a)
    pv = vy * cos - vx * sin  # across it
    cv = (k.cy * k.cos - k.cx * k.sin)[:, None]
    separated |= (pv.max(axis=1, keepdims=True) < cv - b) | (pv.min(axis=1, keepdims=True) > cv + b)
    nx, ny = N[..., 0], N[..., 1]
    centre = nx * k.cx[:, None] + ny * k.cy[:, None]
    reach = a * np.abs(nx * cos + ny * sin) + b * np.abs(ny * cos - nx * sin)
    separated |= ((centre + reach < E[..., 0]) | (centre - reach > E[..., 1])).any(axis=1, keepdims=True)
    result: NDArray[np.bool_] = ~separated[:, 0]
    return result


def _capsules_near_polygons(fp: Footprint, k: _Links, pi: NDArray[np.intp]) -> NDArray[np.bool_]:
    """A capsule touches a convex polygon when its core segment crosses it or comes within r of it.
    Apart, the nearest points are a polygon vertex and the segment, or a segment end and an edge."""
    crossing = _rectangles_overlap_polygons(fp, _Links(k.cx, k.cy, k.cos, k.sin, k.a, np.zeros_like(k.b)), pi)
    V = fp.vertices[pi]  # (m, K, 2)
    u = np.stack([k.cos, k.sin], axis=1)
    p0 = np.stack([k.cx, k.cy], axis=1) - k.a[:, None] * u
    seg = (2 * k.a[:, None] * u)[:, None, :]  # (m, 1, 2)
    d = V - p0[:, None, :]
    t = np.clip(np.sum(d * seg, axis=-1) / np.maximum(np.sum(seg * seg, axis=-1), 1e-24), 0.0, 1.0)
    gap = np.sum((d - t[..., None] * seg) ** 2, axis=-1).min(axis=1)  # (m,), squared
    e = np.roll(V, -1, axis=1) - V
    ee = np.maximum(np.sum(e * e, axis=-1), 1e-24)
    for p in (p0, p0 + seg[:, 0]):
        w = p[:, None, :] - V
        s = np.clip(np.sum(w * e, axis=-1) / ee, 0.0, 1.0)
        gap = np.minimum(gap, np.sum((w - s[..., None] * e) ** 2, axis=-1).min(axis=1))
    result: NDArray[np.bool_] = crossing | (gap <= k.b**2)
    return result


def _links_near_circles(circles: Array, k: _Links, capsule: bool) -> NDArray[np.bool_]:
    """One row per (link, circle) pair."""
    dx, dy = circles[:, 0] - k.cx, circles[:, 1] - k.cy
    du = dx * k.cos + dy * k.sin
    dv = dy * k.cos - dx * k.sin
    radius = circles[:, 2]
    ru = du - np.clip(du, -k.a, k.a)
    if capsule:
        near: NDArray[np.bool_] = ru**2 + dv**2 <= (radius + k.b) ** 2
    else:
        rv = dv - np.clip(dv, -k.b, k.b)
        near = ru**2 + rv**2 <= radius**2
    return near


def rectangle_hits(fp: Footprint, cx: float, cy: float, cos: float, sin: float, a: float, b: float) -> bool:
    """`links_hit` for one rectangle (centre, direction, half length and half width) in plain floats:
    for a single configuration, Python's arithmetic beats a dozen numpy calls and FCL's per-call
    overhead. The same tests, in the same order of operations, as the batched version."""
    ex = a * abs(cos) + b * abs(sin) + _BOX_PAD
    ey = a * abs(sin) + b * abs(cos) + _BOX_PAD
    for lox, loy, hix, hiy, vertices, axes in fp.polygon_rows:
        if cx - ex > hix or cx + ex < lox or cy - ey > hiy or cy + ey < loy:
            continue
        cu = cx * cos + cy * sin
        pu = [x * cos + y * sin for x, y in vertices]
        if max(pu) < cu - a or min(pu) > cu + a:
            continue
        cv = cy * cos - cx * sin
        pv = [y * cos - x * sin for x, y in vertices]
        if max(pv) < cv - b or min(pv) > cv + b:
            continue
        for nx, ny, lo, hi in axes:
            centre = nx * cx + ny * cy
            reach = a * abs(nx * cos + ny * sin) + b * abs(ny * cos - nx * sin)
            if centre + reach < lo or centre - reach > hi:
                break
        else:
            return True
    for x, y, r in fp.circle_rows:
        if cx - ex > x + r or cx + ex < x - r or cy - ey > y + r or cy + ey < y - r:
            continue
        dx, dy = x - cx, y - cy
        du, dv = dx * cos + dy * sin, dy * cos - dx * sin
        ru = du - min(max(du, -a), a)
        rv = dv - min(max(dv, -b), b)
        if ru * ru + rv * rv <= r * r:
            return True
    return False


def segments_hit(fp: Footprint, a: Array, b: Array, radius: float) -> NDArray[np.bool_]:
    """(n,) whether the disc of `radius` swept along a[i] → b[i] (a point where a[i] == b[i]) may touch
    an obstacle: exact for circles, and for polygons a separating-axis test over every edge normal and
    the segment's own normal, with the polygon's extents widened by `radius`. That stands for the
    polygon grown by `radius` with square corners, a superset of the true rounded one: never free where
    the disc touches, at worst a collision within `radius` of a corner (the point robot's radius is a
    hair, 1e-6 unless a spec sets one)."""
    n = len(a)
    hit: NDArray[np.bool_] = np.zeros(n, dtype=bool)
    d = b - a
    if len(fp.vertices):
        p, k = fp.vertices.shape[:2]
        normals = fp.normals.reshape(-1, 2).T  # (2, P·K): plain matmuls beat einsum several times
        lo = fp.extents[..., 0].reshape(-1) - radius
        hi = fp.extents[..., 1].reshape(-1) + radius
        pa, pb = a @ normals, b @ normals  # (n, P·K)
        apart = (np.minimum(pa, pb) > hi) | (np.maximum(pa, pb) < lo)
        separated = apart.reshape(n, p, k).any(axis=2)  # (n, P)
        length = np.hypot(d[:, 0], d[:, 1])
        m = np.divide(np.stack([-d[:, 1], d[:, 0]], axis=1), length[:, None], out=np.zeros_like(d),
                      where=length[:, None] > 1e-12)
        pv = (m @ fp.vertices.reshape(-1, 2).T).reshape(n, p, k)
        pm = np.sum(m * a, axis=1)[:, None]
        separated |= (pm - radius > pv.max(axis=2)) | (pm + radius < pv.min(axis=2))
        hit |= ~separated.all(axis=1)
    if len(fp.circles):
        c, reach = fp.circles[:, :2], fp.circles[:, 2] + radius
        dd = np.maximum(np.sum(d * d, axis=1), 1e-24)[:, None]
        wx = c[None, :, 0] - a[:, :1]  # (n, C)
        wy = c[None, :, 1] - a[:, 1:]
        t = np.clip((wx * d[:, :1] + wy * d[:, 1:]) / dd, 0.0, 1.0)
        gx, gy = wx - t * d[:, :1], wy - t * d[:, 1:]
        hit |= (gx * gx + gy * gy <= reach[None, :] ** 2).any(axis=1)
    return hit
