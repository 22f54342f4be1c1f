"""Rotations: quaternions [x, y, z, w] (PyBullet's order) and URDF's rpy.

URDF's rpy (which the grasp language's `pose rpy(...)` uses) turns about the fixed world x axis
(roll), then y (pitch), then z (yaw): R = Rz(yaw) Ry(pitch) Rx(roll).
"""

import math

import numpy as np


def quat_from_rpy(roll, pitch, yaw):
    """Unit quaternion [x, y, z, w] of R = Rz(yaw) Ry(pitch) Rx(roll), w >= 0."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    q = [
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    ]
    return canonical(q)


def rpy_from_quat(q):
    """URDF rpy (radians) of a unit quaternion [x, y, z, w]; pitch in [-pi/2, pi/2].

    At gimbal lock (pitch = +-90 deg) roll and yaw are not separate; the whole turn is put in yaw
    (roll = 0), which gives back the same rotation.
    """
    x, y, z, w = normalised(q)
    sinp = 2 * (w * y - z * x)
    if abs(sinp) >= 1 - 1e-12:
        pitch = math.copysign(math.pi / 2, sinp)
        # With pitch = +-90 deg only yaw -+ roll matters; take roll = 0.
        yaw = -2 * math.atan2(x, w) if sinp > 0 else 2 * math.atan2(x, w)
        return 0.0, pitch, wrap(yaw)
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(sinp)
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


def wrap(a):
    """An angle in (-pi, pi]."""
    a = math.fmod(a + math.pi, 2 * math.pi)
    if a <= 0:
        a += 2 * math.pi
    return a - math.pi


def normalised(q):
    n = math.sqrt(sum(c * c for c in q))
    if n == 0 or not math.isfinite(n):
        raise ValueError(f"not a rotation quaternion: {q}")
    return [c / n for c in q]


def canonical(q):
    """The unit quaternion with w >= 0 (q and -q are the same rotation)."""
    q = normalised(q)
    return [-c for c in q] if q[3] < 0 else q


def matrix_from_quat(q):
    """3x3 rotation matrix (numpy) of a quaternion [x, y, z, w]."""
    x, y, z, w = normalised(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_from_matrix(m):
    """Unit quaternion [x, y, z, w] (w >= 0) of a 3x3 rotation matrix (Shepperd's method)."""
    m = np.asarray(m, dtype=float)
    t = m[0, 0] + m[1, 1] + m[2, 2]
    if t > 0:
        s = math.sqrt(t + 1) * 2
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, s / 4]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        q = [s / 4, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] > m[2, 2]:
        s = math.sqrt(1 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        q = [(m[0, 1] + m[1, 0]) / s, s / 4, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = math.sqrt(1 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, s / 4, (m[1, 0] - m[0, 1]) / s]
    return canonical(q)


def quat_multiply(a, b):
    """Hamilton product a * b ([x, y, z, w]): the rotation b, then a."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]


def rotation_angle_between(a, b):
    """The angle (radians) of the rotation that takes quaternion a to b."""
    ax, ay, az, aw = normalised(a)
    d = quat_multiply([-ax, -ay, -az, aw], normalised(b))
    # atan2 rather than acos of the dot product, which loses half the digits near 0.
    return 2 * math.atan2(math.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2), abs(d[3]))


def random_quat(rng):
    """A uniformly distributed rotation (Shoemake 1992) from a random.Random."""
    u1, u2, u3 = rng.random(), rng.random(), rng.random()
    a, b = math.sqrt(1 - u1), math.sqrt(u1)
    q = [
        a * math.sin(2 * math.pi * u2),
        a * math.cos(2 * math.pi * u2),
        b * math.sin(2 * math.pi * u3),
        b * math.cos(2 * math.pi * u3),
    ]
    return canonical(q)
