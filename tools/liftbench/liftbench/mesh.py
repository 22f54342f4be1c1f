"""Meshes read the way the planner and PyBullet read them, and the mass properties and footprint
the benchmark needs (numpy only, no mesh library).

A mesh is a list of pieces, each (vertices (n, 3), triangles (m, 3) int): an OBJ's `o` / `g`
groups (PyBullet makes one convex hull of each), or one piece for an STL.
"""

import math
import struct
from pathlib import Path

import numpy as np


class MeshError(Exception):
    pass


def load(path, scale=1.0):
    """The pieces of an .obj or .stl file, vertices multiplied by `scale` (to metres)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".obj":
        pieces = _load_obj(path)
    elif suffix == ".stl":
        pieces = [_load_stl(path)]
    else:
        raise MeshError(f"{path}: only .obj and .stl meshes are read")
    pieces = [(v * scale, t) for v, t in pieces if len(t) > 0]
    if not pieces:
        raise MeshError(f"{path}: no triangles")
    if not all(np.isfinite(v).all() for v, _ in pieces):
        # random_urdfs 168 has `v nan nan nan` lines: neither the planner nor PyBullet can use it.
        raise MeshError(f"{path}: a vertex is not a finite number")
    return pieces


def _load_obj(path):
    verts = []
    groups = [[]]
    for line in path.read_text(errors="replace").splitlines():
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "v" and len(parts) >= 4:
            verts.append([float(parts[1]), float(parts[2]), float(parts[3])])
        elif parts[0] in ("o", "g"):
            if groups[-1]:
                groups.append([])
        elif parts[0] == "f" and len(parts) >= 4:
            idx = []
            for p in parts[1:]:
                i = int(p.split("/")[0])
                idx.append(i - 1 if i > 0 else len(verts) + i)
            for k in range(1, len(idx) - 1):
                groups[-1].append([idx[0], idx[k], idx[k + 1]])
    if not verts:
        raise MeshError(f"{path}: no vertices")
    all_v = np.array(verts, dtype=float)
    pieces = []
    for g in groups:
        if not g:
            continue
        tris = np.array(g, dtype=np.int64)
        if tris.min() < 0 or tris.max() >= len(all_v):
            raise MeshError(f"{path}: a face names a vertex that does not exist")
        used, inverse = np.unique(tris.ravel(), return_inverse=True)
        pieces.append((all_v[used], inverse.reshape(-1, 3)))
    return pieces


def _load_stl(path):
    data = path.read_bytes()
    if len(data) >= 84:
        (n,) = struct.unpack_from("<I", data, 80)
        if 84 + 50 * n == len(data):
            rec = np.frombuffer(data, dtype=np.uint8, offset=84, count=50 * n).reshape(n, 50)
            v = np.frombuffer(rec[:, 12:48].tobytes(), dtype="<f4").reshape(n * 3, 3)
            return _weld(v.astype(float))
    pts = []
    for line in data.decode("ascii", errors="replace").splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[0] == "vertex":
            pts.append([float(parts[1]), float(parts[2]), float(parts[3])])
    if not pts or len(pts) % 3:
        raise MeshError(f"{path}: not a binary or ASCII STL")
    return _weld(np.array(pts, dtype=float))


def _weld(corners):
    """Triangle soup (3 rows a triangle) to shared vertices (exact duplicates merged)."""
    uniq, inverse = np.unique(corners, axis=0, return_inverse=True)
    return uniq, inverse.reshape(-1, 3)


def write_obj(path, pieces):
    """Write pieces as one OBJ with an `o` group each (for PyBullet's V-HACD, which reads OBJ)."""
    lines = []
    base = 1
    for k, (v, t) in enumerate(pieces):
        lines.append(f"o piece_{k}")
        lines.extend(f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in v)
        lines.extend(f"f {a + base} {b + base} {c + base}" for a, b, c in t)
        base += len(v)
    Path(path).write_text("\n".join(lines) + "\n")


def all_vertices(pieces):
    return np.vstack([v for v, _ in pieces])


def mass_properties(pieces):
    """Volume (m^3), centre of mass and inertia tensor per unit density about it, of the pieces
    taken as solids (divergence theorem over each closed piece; pieces that overlap count twice,
    as they would in a union of convex hulls weighed piece by piece).

    A piece that encloses no volume (open or flat) falls back to its convex hull's box: the
    benchmark needs a plausible inertia, not an exact one, for such a piece.
    """
    total_v = 0.0
    first = np.zeros(3)
    second = np.zeros((3, 3))
    for v, t in pieces:
        vol, f, s = _solid_integrals(v, t)
        if vol < 0:
            vol, f, s = -vol, -f, -s
        if vol <= 1e-15:
            vol, f, s = _box_integrals(v)
        total_v += vol
        first += f
        second += s
    if total_v <= 0:
        raise MeshError("the mesh encloses no volume")
    com = first / total_v
    # Inertia about the origin from the second moments, then moved to the centre of mass.
    inertia_o = np.trace(second) * np.eye(3) - second
    d = com
    inertia = inertia_o - total_v * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
    return total_v, com, inertia / total_v


def _solid_integrals(v, t):
    """Signed volume, first moments and second moments (integral of x x^T) of a closed mesh."""
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    det = np.einsum("ij,ij->i", a, np.cross(b, c))
    vol = det.sum() / 6.0
    first = (det[:, None] * (a + b + c)).sum(axis=0) / 24.0
    # Integral of x_i x_j over the tetrahedron (0, a, b, c) = det/120 (sum of products incl. squares).
    s = a + b + c
    second = np.zeros((3, 3))
    for i in range(3):
        for j in range(3):
            term = s[:, i] * s[:, j] + a[:, i] * a[:, j] + b[:, i] * b[:, j] + c[:, i] * c[:, j]
            second[i, j] = (det * term).sum() / 120.0
    return vol, first, second


def _box_integrals(v):
    lo, hi = v.min(axis=0), v.max(axis=0)
    size = np.maximum(hi - lo, 1e-6)
    vol = float(np.prod(size))
    c = (lo + hi) / 2
    second = vol * (np.diag(size**2) / 12.0 + np.outer(c, c))
    return vol, vol * c, second


def convex_hull_2d(points):
    """Convex hull of 2-D points (Andrew's monotone chain), counter-clockwise, no repeats."""
    pts = sorted(set(map(tuple, np.round(np.asarray(points, dtype=float), 12))))
    if len(pts) <= 2:
        return [np.array(p) for p in pts]

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return [np.array(p) for p in lower[:-1] + upper[:-1]]


def footprint(points_xy):
    """The minimum-area rectangle around 2-D points: (centre (2,), short_axis (2,), short side,
    long side). The short axis is a unit vector across the narrower side; its sign is fixed (first
    non-zero component positive) so the result is deterministic."""
    hull = convex_hull_2d(points_xy)
    if len(hull) == 1:
        return hull[0], np.array([1.0, 0.0]), 0.0, 0.0
    best = None
    for i in range(len(hull)):
        e = hull[(i + 1) % len(hull)] - hull[i]
        n = math.hypot(e[0], e[1])
        if n == 0:
            continue
        u = e / n
        w = np.array([-u[1], u[0]])
        h = np.array(hull)
        pu, pw = h @ u, h @ w
        area = (pu.max() - pu.min()) * (pw.max() - pw.min())
        if best is None or area < best[0] - 1e-15:
            best = (area, u, w, pu, pw)
    _, u, w, pu, pw = best
    lu, lw = pu.max() - pu.min(), pw.max() - pw.min()
    centre = u * (pu.max() + pu.min()) / 2 + w * (pw.max() + pw.min()) / 2
    short, short_len, long_len = (u, lu, lw) if lu <= lw else (w, lw, lu)
    if short[0] < -1e-12 or (abs(short[0]) <= 1e-12 and short[1] < 0):
        short = -short
    return centre, short, float(short_len), float(long_len)


def fits_opening(points_world, max_opening):
    """Whether a settled object fits the hand: the shorter side of the minimum-area rectangle
    around its footprint (its vertices seen from above) is at most the hand's opening."""
    _, _, short, _ = footprint(np.asarray(points_world)[:, :2])
    return short <= max_opening
