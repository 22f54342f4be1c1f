"""The lift benchmark's pure functions: rotations, the grasp-language pose, fits-the-opening,
mass properties, the random set's limits; and that the simulator places a model frame where it
is told (the check must not inherit a pose bug of its own)."""

import math
import random

import numpy as np
import pytest

from liftbench import mesh, objects, problems, rotation


def rotations(n=200):
    rng = random.Random(7)
    return [rotation.random_quat(rng) for _ in range(n)]


def same_rotation(a, b, tol=1e-9):
    return rotation.rotation_angle_between(a, b) < tol


@pytest.mark.parametrize("q", rotations())
def test_quaternion_to_rpy_and_back_is_the_same_rotation(q):
    r, p, y = rotation.rpy_from_quat(q)
    assert -math.pi / 2 <= p <= math.pi / 2
    assert same_rotation(rotation.quat_from_rpy(r, p, y), q)


def test_rpy_is_urdf_fixed_axes_x_then_y_then_z():
    # R = Rz(yaw) Ry(pitch) Rx(roll), built from the elementary matrices.
    r, p, y = 0.3, -0.7, 2.1

    def rx(a):
        return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])

    def ry(a):
        return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])

    def rz(a):
        return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])

    expected = rz(y) @ ry(p) @ rx(r)
    got = rotation.matrix_from_quat(rotation.quat_from_rpy(r, p, y))
    assert np.allclose(got, expected, atol=1e-12)
    assert np.allclose(rotation.rpy_from_quat(rotation.quat_from_matrix(expected)), (r, p, y))


def test_pitch_90_deg_lays_the_z_axis_along_x():
    # docs/LANGUAGE.md: `pose rpy(pitch: 90 deg)` lays a cylinder (axis z) along x.
    m = rotation.matrix_from_quat(rotation.quat_from_rpy(0, math.pi / 2, 0))
    assert np.allclose(m @ [0, 0, 1], [1, 0, 0], atol=1e-12)


@pytest.mark.parametrize("pitch", [math.pi / 2, -math.pi / 2])
def test_gimbal_lock_gives_back_the_same_rotation(pitch):
    q = rotation.quat_from_rpy(0.4, pitch, -1.1)
    r, p, y = rotation.rpy_from_quat(q)
    assert p == pytest.approx(pitch)
    assert same_rotation(rotation.quat_from_rpy(r, p, y), q, 1e-6)


def test_agrees_with_pybullet_euler_convention():
    pb = pytest.importorskip("pybullet")
    for q in rotations(50):
        assert np.allclose(pb.getEulerFromQuaternion(q), rotation.rpy_from_quat(q), atol=1e-6)
        rpy = rotation.rpy_from_quat(q)
        assert same_rotation(pb.getQuaternionFromEuler(rpy), q, 1e-6)


@pytest.mark.parametrize("q", rotations(30))
def test_pose_text_round_trips_through_the_grasp_language(q):
    pos = [0.0123, -0.0456, 0.0789]
    text = problems.pose_text(pos, q)
    assert text.startswith("pose rpy(roll: ")
    p2, q2 = problems.parse_pose(text)
    assert np.allclose(p2, pos, atol=1e-9)
    assert same_rotation(q2, q, 1e-8)


def test_quantities_read_with_their_units():
    assert problems.length("25.4 mm") == pytest.approx(0.0254)
    assert problems.length("1 inch") == pytest.approx(0.0254)
    assert problems.mass("58 g") == pytest.approx(0.058)
    with pytest.raises(problems.ProblemError):
        problems.length("3 furlongs")


def box_points(x, y, z, yaw=0.0):
    pts = np.array([[sx * x / 2, sy * y / 2, sz * z / 2 + z / 2]
                    for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    c, s = math.cos(yaw), math.sin(yaw)
    return pts @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]).T


def test_footprint_of_a_turned_box_is_its_sides_and_the_short_axis():
    pts = box_points(0.06, 0.14, 0.05, yaw=math.radians(30))
    centre, axis, short, long_ = mesh.footprint(pts[:, :2])
    assert short == pytest.approx(0.06)
    assert long_ == pytest.approx(0.14)
    assert np.allclose(centre, [0, 0], atol=1e-12)
    # The short side of a box turned 30 deg is along (cos 30, sin 30).
    assert abs(axis @ [math.cos(math.radians(30)), math.sin(math.radians(30))]) == \
        pytest.approx(1.0)


def test_fits_the_opening_uses_the_narrower_horizontal_side():
    opening = 0.085
    assert mesh.fits_opening(box_points(0.084, 0.3, 0.2, yaw=1.0), opening)
    assert not mesh.fits_opening(box_points(0.086, 0.3, 0.02, yaw=1.0), opening)
    # Height does not matter: a tall thin box fits, a flat wide one does not.
    assert mesh.fits_opening(box_points(0.05, 0.05, 0.5), opening)
    assert not mesh.fits_opening(box_points(0.2, 0.2, 0.01), opening)


def cube_pieces(side, centre):
    v = np.array([[x, y, z] for x in (0, side) for y in (0, side) for z in (0, side)],
                 dtype=float) + np.asarray(centre) - side / 2
    # Outward-facing triangles of the cube (vertex index = 4x + 2y + z).
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = []
    for a, b, c, d in quads:
        tris += [(a, b, c), (a, c, d)]
    return [(v, np.array(tris))]


def test_mass_properties_of_a_cube_are_the_closed_forms():
    side = 0.02
    vol, com, inertia = mesh.mass_properties(cube_pieces(side, [0.01, -0.02, 0.03]))
    assert vol == pytest.approx(side**3)
    assert np.allclose(com, [0.01, -0.02, 0.03])
    # Per unit mass: side^2 / 6 about each axis through the centre.
    assert np.allclose(inertia, np.eye(3) * side * side / 6, atol=1e-12)


def test_random_set_refuses_the_evaluation_objects():
    assert objects.random_indices(first=20) == list(range(20))
    assert objects.random_indices(span=(480, 499))[-1] == 499
    assert len(objects.random_indices()) == 500
    for bad in [dict(first=501), dict(span=(490, 500)), dict(span=(500, 999)), dict(first=0)]:
        with pytest.raises(ValueError):
            objects.random_indices(**bad)


def test_the_simulator_places_the_model_frame_where_it_is_told():
    pytest.importorskip("pybullet")
    from liftbench import sim

    # A cube whose centre of mass is off the model origin: the inertial frame must not leak
    # into the pose.
    pieces = cube_pieces(0.04, [0.03, 0.01, 0.02])
    mesh_path = __import__("tempfile").mkdtemp() + "/cube.obj"
    mesh.write_obj(mesh_path, pieces)
    _, com, inertia = mesh.mass_properties(pieces)
    body = sim.Body(shape=("mesh", mesh_path, 1.0), mass=0.2, com=com, inertia=inertia)
    cid = sim.connect()
    try:
        for q in rotations(5):
            sim._reset_world(cid)
            pos = [0.1, -0.2, 0.5]
            oid = sim.add_object(cid, body, pos, q)
            p2, q2 = sim.model_pose(cid, oid)
            assert np.allclose(p2, pos, atol=1e-9)
            assert same_rotation(q2, q, 1e-7)
            import pybullet as pb

            got = np.array(pb.getBasePositionAndOrientation(oid, physicsClientId=cid)[0])
            assert np.allclose(got, rotation.matrix_from_quat(q) @ com + pos, atol=1e-9)
    finally:
        import pybullet as pb

        pb.disconnect(cid)


def test_a_box_is_lifted_with_the_squeeze_friction_needs_and_dropped_with_a_third_of_it():
    pytest.importorskip("pybullet")
    from liftbench import sim

    # 0.1 kg, 40 mm cube on the table; mu 1: two pads hold it from m g / (2 mu) = 0.49 N each.
    half = 0.02
    body = sim.Body(shape=("box", [half] * 3), mass=0.1, com=np.zeros(3),
                    inertia=np.eye(3) * (2 * half) ** 2 / 6)
    jaw = sim.Gripper(pad=(0.022, 0.038), thickness=0.012, max_opening=0.085, max_force=235.0,
                      mu=1.0)
    needed = 0.1 * sim.GRAVITY / 2
    cid = sim.connect()
    try:
        results = {}
        for factor in (2.0, 1 / 3):
            grip = sim.Grip(position=np.array([0.0, 0.0, half]),
                            approach=np.array([0.0, 0.0, -1.0]),
                            closing=np.array([1.0, 0.0, 0.0]), opening=0.06,
                            squeeze=needed * factor)
            results[factor] = sim.lift(body, [0, 0, half], [0, 0, 0, 1], jaw, grip, cid=cid)
    finally:
        import pybullet as pb

        pb.disconnect(cid)
    held, weak = results[2.0], results[1 / 3]
    assert held.result == "held", held
    assert held.rise == pytest.approx(sim.LIFT_HEIGHT, abs=0.005)
    assert held.extra["width_closed"] == pytest.approx(2 * half, abs=0.001)
    assert weak.result == "dropped", weak
