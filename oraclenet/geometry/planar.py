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

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]

__all__ = ["Footprint", "assemble_footprint", "links_hit", "segments_hit"]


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
    `half_lengths` is (L,), or (n, L) where every row's links differ (the point robot's motions)."""
    u = np.stack([np.cos(angles), np.sin(angles)], axis=-1)  # (n, L, 2) along the link
    v = np.stack([-u[..., 1], u[..., 0]], axis=-1)  # across it
    a = half_lengths if half_lengths.ndim == 2 else half_lengths[None, :]
    b = half_widths[None, :]
    hit: NDArray[np.bool_] = np.zeros(centres.shape[:2], dtype=bool)
    if len(fp.vertices):
        near = (_capsules_near_polygons if capsule else _rectangles_overlap_polygons)(fp, centres, u, v, a, b)
        hit = np.logical_or(hit, near)
    if len(fp.circles):
        hit = np.logical_or(hit, _links_near_circles(fp.circles, centres, u, v, a, b, capsule))
    result: NDArray[np.bool_] = np.any(hit, axis=1)
    return result


def _interval_separated(lo1: Array, hi1: Array, lo2: Array, hi2: Array) -> NDArray[np.bool_]:
    out: NDArray[np.bool_] = np.logical_or(hi1 < lo2, hi2 < lo1)
    return out


def _rectangles_overlap_polygons(fp: Footprint, c: Array, u: Array, v: Array, a: Array, b: Array) -> NDArray[np.bool_]:
    """Separating axis test over the rectangle's two axes and every polygon edge normal."""
    V, N = fp.vertices, fp.normals
    separated = np.zeros((*c.shape[:2], len(V)), dtype=bool)  # (n, L, P)
    for axis, half in ((u, a), (v, b)):
        proj = np.einsum("nld,pkd->nlpk", axis, V)
        centre = np.einsum("nld,nld->nl", axis, c)[..., None]
        separated |= _interval_separated(
            proj.min(axis=3), proj.max(axis=3), (centre - half[..., None]), (centre + half[..., None])
        )
    centre = np.einsum("nld,pkd->nlpk", c, N)
    reach = a[..., None, None] * np.abs(np.einsum("nld,pkd->nlpk", u, N)) + b[..., None, None] * np.abs(
        np.einsum("nld,pkd->nlpk", v, N)
    )
    lo, hi = fp.extents[..., 0], fp.extents[..., 1]
    separated = np.logical_or(separated, _interval_separated(centre - reach, centre + reach, lo, hi).any(axis=3))
    result: NDArray[np.bool_] = np.any(~separated, axis=2)
    return result


def _capsules_near_polygons(fp: Footprint, c: Array, u: Array, v: Array, a: Array, r: Array) -> NDArray[np.bool_]:
    """A capsule touches a convex polygon when its core segment crosses it or comes within r of it.
    Apart, the nearest points are a polygon vertex and the segment, or a segment end and an edge."""
    V = fp.vertices
    crossing = _rectangles_overlap_polygons(fp, c, u, v, a, np.zeros_like(r))  # the bare segment
    p0 = c - a[..., None] * u
    p1 = c + a[..., None] * u
    d = V[None, None] - p0[:, :, None, None, :]  # (n, L, P, K, 2)
    seg = (p1 - p0)[:, :, None, None, :]
    t = np.clip(np.sum(d * seg, axis=-1) / np.maximum(np.sum(seg * seg, axis=-1), 1e-24), 0.0, 1.0)
    gap = np.sum((d - t[..., None] * seg) ** 2, axis=-1).min(axis=3)  # (n, L, P), squared
    e = (np.roll(V, -1, axis=1) - V)[None, None]
    for p in (p0, p1):
        w = p[:, :, None, None, :] - V[None, None]
        s = np.clip(np.sum(w * e, axis=-1) / np.maximum(np.sum(e * e, axis=-1), 1e-24), 0.0, 1.0)
        gap = np.minimum(gap, np.sum((w - s[..., None] * e) ** 2, axis=-1).min(axis=3))
    result: NDArray[np.bool_] = crossing | (gap <= r[..., None] ** 2).any(axis=2)
    return result


def _links_near_circles(
    circles: Array, c: Array, u: Array, v: Array, a: Array, b: Array, capsule: bool
) -> NDArray[np.bool_]:
    d = circles[None, None, :, :2] - c[:, :, None, :]  # (n, L, C, 2)
    du = np.einsum("nlcd,nld->nlc", d, u)
    dv = np.einsum("nlcd,nld->nlc", d, v)
    radius = circles[None, None, :, 2]
    ru = du - np.clip(du, -a[..., None], a[..., None])
    if capsule:
        near = ru**2 + dv**2 <= (radius + b[..., None]) ** 2
    else:
        rv = dv - np.clip(dv, -b[..., None], b[..., None])
        near = ru**2 + rv**2 <= radius**2
    result: NDArray[np.bool_] = near.any(axis=2)
    return result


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
