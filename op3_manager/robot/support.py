"""Support polygons on flat ground: pure 2D geometry in the world x-y plane (metres)."""
import functools
import math

import numpy as np


def _cross2(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


@functools.lru_cache(maxsize=8)
def _corners_in_sole(length, width):
    """The corners (4, 4) of a sole rectangle in its own frame, homogeneous (read-only)."""
    local = np.array([[length / 2, width / 2, 0, 1], [-length / 2, width / 2, 0, 1],
                      [-length / 2, -width / 2, 0, 1], [length / 2, -width / 2, 0, 1]])
    local.flags.writeable = False
    return local


def sole_corners(sole_pose, sole_size):
    """The four corners (4, 2) of a sole rectangle of size (length, width) centred on its frame."""
    length, width = sole_size
    return (_corners_in_sole(float(length), float(width)) @ np.asarray(sole_pose).T)[:, :2]


def convex_hull(points):
    """Counter-clockwise convex hull of 2D points (Andrew's monotone chain), (m, 2). The points
    as Python floats: sorting and comparing numpy scalars costs ten times as much for the 8
    corners of two soles, and the arithmetic is the same double precision."""
    pts = sorted(map(tuple, np.asarray(points, dtype=float).tolist()))
    if len(pts) <= 2:
        return np.array(pts)

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and _cross2(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out
    lower, upper = half(pts), half(pts[::-1])
    return np.array(lower[:-1] + upper[:-1])


def support_polygon(sole_poses, sole_size):
    """Convex hull of the soles in contact (a list of 4x4 world poses); one sole's rectangle
    as it is (sole_corners gives it counter-clockwise for a sole facing up)."""
    if len(sole_poses) == 1 and np.asarray(sole_poses[0])[2, 2] > 0.0:
        return sole_corners(sole_poses[0], sole_size)
    return convex_hull(np.vstack([sole_corners(p, sole_size) for p in sole_poses]))


def signed_distance(polygon, point):
    """Distance (m) from point to the polygon's boundary: negative inside, positive outside.
    ``polygon``: (n, 2) counter-clockwise vertices (as convex_hull gives them). Plain floats:
    for the 4 to 8 vertices of a support polygon numpy's per-call cost would dominate."""
    vertices = [tuple(v) for v in np.asarray(polygon, dtype=float)[:, :2].tolist()]
    px, py = float(point[0]), float(point[1])
    inside = True
    best = math.inf
    for (ax, ay), (bx, by) in zip(vertices, vertices[1:] + vertices[:1]):
        abx, aby, apx, apy = bx - ax, by - ay, px - ax, py - ay
        if abx * apy - aby * apx < 0.0:
            inside = False
        t = min(1.0, max(0.0, (apx * abx + apy * aby) / max(abx * abx + aby * aby, 1e-18)))
        best = min(best, math.hypot(apx - t * abx, apy - t * aby))
    return -best if inside else best
