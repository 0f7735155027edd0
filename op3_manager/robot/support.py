"""Support polygons on flat ground: pure 2D geometry in the world x-y plane (metres)."""
import numpy as np


def _cross2(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def sole_corners(sole_pose, sole_size):
    """The four corners (4, 2) of a sole rectangle of size (length, width) centred on its frame."""
    length, width = sole_size
    local = np.array([[length / 2, width / 2, 0, 1], [-length / 2, width / 2, 0, 1],
                      [-length / 2, -width / 2, 0, 1], [length / 2, -width / 2, 0, 1]])
    return (local @ np.asarray(sole_pose).T)[:, :2]


def convex_hull(points):
    """Counter-clockwise convex hull of 2D points (Andrew's monotone chain)."""
    pts = sorted(map(tuple, np.asarray(points, dtype=float)))
    if len(pts) <= 2:
        return np.array(pts)

    def half(seq):
        out = []
        for p in seq:
            while len(out) >= 2 and _cross2(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out
    lower, upper = half(pts), half(list(reversed(pts)))
    return np.array(lower[:-1] + upper[:-1])


def support_polygon(sole_poses, sole_size):
    """Convex hull of the soles in contact (a list of 4x4 world poses)."""
    return convex_hull(np.vstack([sole_corners(p, sole_size) for p in sole_poses]))


def signed_distance(polygon, point):
    """Distance (m) from point to the polygon's boundary: negative inside, positive outside.
    ``polygon``: (n, 2) counter-clockwise vertices (as convex_hull gives them)."""
    a = np.asarray(polygon, dtype=float)
    ab = np.roll(a, -1, axis=0) - a          # each edge, from its vertex to the next
    ap = np.asarray(point, dtype=float)[:2] - a
    inside = bool(np.all(ab[:, 0] * ap[:, 1] - ab[:, 1] * ap[:, 0] >= 0.0))
    t = np.clip(np.einsum('ij,ij->i', ap, ab) / np.maximum(np.einsum('ij,ij->i', ab, ab), 1e-18), 0.0, 1.0)
    offsets = ap - t[:, None] * ab           # from the nearest point of each edge to the point
    best = float(np.sqrt(np.einsum('ij,ij->i', offsets, offsets).min()))
    return -best if inside else best
