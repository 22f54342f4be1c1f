"""PyBullet (DIRECT mode): settling an object, and a free parallel-jaw gripper lifting it.

Simulation parameters: time step 1/480 s, 300 solver iterations, gravity 9.81 m/s^2. On random
000-119, no planner result changed with the step halved; 3 of the heuristic's 120 grips
(marginal ones, which squeeze a blob out of the jaw) flip either way, and 100 iterations flipped
2 more (see the README).
Settling uses 1/480 s and 100 iterations always, so the problems do not change with the lift's
parameters. Each trial starts from a reset world: a result does not depend on what ran before.

Friction: PyBullet multiplies the two bodies' coefficients. The object gets 1, the pads the plan's
mu (pad against the object's material), so pad-object contacts have the plan's mu; the table gets
TABLE_FRICTION, so the object slides on it with that coefficient.
"""

import math
from dataclasses import dataclass, field

import numpy as np
import pybullet as pb

from . import rotation

TIME_STEP = 1.0 / 480.0
SOLVER_ITERATIONS = 300
# Settling always uses these, so that the problems (the settled poses) stay the same when the lift
# trials run with other parameters to check the results do not depend on them.
SETTLE_TIME_STEP = 1.0 / 480.0
SETTLE_SOLVER_ITERATIONS = 100
GRAVITY = 9.81
TABLE_FRICTION = 0.5
# Torsional friction of a soft pad, as a length (torque = SPIN * normal force): (2/3) a with
# a = 3 mm, the patch radius of a 0.5 mm sink-in on a 20 mm radius (docs/PLAN_JSON.md's contact
# patch); multiplied by mu on the pads.
PAD_SPIN_LENGTH = 0.002
# PyBullet pads a convex hull by a collision margin of 1 mm by default, which would make every
# mesh 2 mm wider between the pads than the planner sees it; 0.2 mm keeps contacts robust.
OBJECT_MARGIN = 0.0002
PAD_MASS = 0.02
COUPLED = True  # the pads move symmetrically (see _add_gripper)
BASE_MASS = 0.5
APPROACH_SPEED = 0.1  # m/s
CLOSE_TIME = 1.0  # s
CLOSE_SPEED = 0.1  # m/s, each pad
LIFT_HEIGHT = 0.10
LIFT_TIME = 1.0
HOLD_TIME = 1.0
HELD_RISE = 0.08  # the object counts as lifted when it rose by more than this


@dataclass
class Body:
    """An object as the simulator builds it.

    shape: ("mesh", path, scale) with the OBJ/STL PyBullet reads (one convex hull per `o` group),
    ("box", half_extents), ("cylinder", radius, length) or ("sphere", radius), in the model frame.
    com, inertia: centre of mass (model frame) and inertia tensor about it per unit mass.
    """

    shape: tuple
    mass: float
    com: np.ndarray
    inertia: np.ndarray


@dataclass
class Gripper:
    """A parallel jaw: pad [width, length] (m), finger thickness (m), opening and force limits."""

    pad: tuple
    thickness: float
    max_opening: float
    max_force: float
    mu: float


@dataclass
class Grip:
    """What the gripper executes: g, v_a, v_o (world), opening during the approach, squeeze per
    finger (N, already capped by the hand's max force)."""

    position: np.ndarray
    approach: np.ndarray
    closing: np.ndarray
    opening: float
    squeeze: float
    standoff: float = 0.06


@dataclass
class Outcome:
    result: str  # "held" or "dropped"
    rise: float  # how far the centre of mass rose (m)
    touching: tuple  # (pad a, pad b) touching the object at the end
    detail: str = ""
    moved_before_close: float = 0.0  # how far the object was pushed during the approach (m)
    extra: dict = field(default_factory=dict)


def connect():
    """A DIRECT-mode client (no window), its id."""
    return pb.connect(pb.DIRECT)


def _reset_world(cid, support_z=0.0, settling=False):
    pb.resetSimulation(physicsClientId=cid)
    pb.setGravity(0, 0, -GRAVITY, physicsClientId=cid)
    pb.setTimeStep(SETTLE_TIME_STEP if settling else TIME_STEP, physicsClientId=cid)
    pb.setPhysicsEngineParameter(
        numSolverIterations=SETTLE_SOLVER_ITERATIONS if settling else SOLVER_ITERATIONS,
        deterministicOverlappingPairs=1,
        physicsClientId=cid,
    )
    plane = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=cid)
    table = pb.createMultiBody(0, plane, basePosition=[0, 0, support_z], physicsClientId=cid)
    pb.changeDynamics(
        table,
        -1,
        lateralFriction=TABLE_FRICTION,
        spinningFriction=0.0,
        rollingFriction=0.0,
        restitution=0.0,
        physicsClientId=cid,
    )
    return table


def _collision_shape(cid, shape):
    kind = shape[0]
    if kind == "mesh":
        _, path, scale = shape
        return pb.createCollisionShape(
            pb.GEOM_MESH, fileName=str(path), meshScale=[scale] * 3, physicsClientId=cid
        )
    if kind == "box":
        return pb.createCollisionShape(
            pb.GEOM_BOX, halfExtents=list(shape[1]), physicsClientId=cid
        )
    if kind == "cylinder":
        return pb.createCollisionShape(
            pb.GEOM_CYLINDER, radius=shape[1], height=shape[2], physicsClientId=cid
        )
    if kind == "sphere":
        return pb.createCollisionShape(pb.GEOM_SPHERE, radius=shape[1], physicsClientId=cid)
    raise ValueError(f"the simulator cannot build a {kind}")


def add_object(cid, body, position, orientation):
    """The object with its model frame at (position, orientation) in the world; its id.

    PyBullet's base pose is the inertial frame's (centre of mass, principal axes), so the model
    pose is converted here and back in `model_pose`.
    """
    col = _collision_shape(cid, body.shape)
    evals, evecs = np.linalg.eigh(np.asarray(body.inertia))
    if np.linalg.det(evecs) < 0:
        evecs[:, 2] = -evecs[:, 2]
    q_inertial = rotation.quat_from_matrix(evecs)
    oid = pb.createMultiBody(
        baseMass=body.mass,
        baseCollisionShapeIndex=col,
        baseInertialFramePosition=list(map(float, body.com)),
        baseInertialFrameOrientation=q_inertial,
        physicsClientId=cid,
    )
    diag = [max(float(e), 1e-9) * body.mass for e in evals]
    pb.changeDynamics(
        oid,
        -1,
        localInertiaDiagonal=diag,
        lateralFriction=1.0,
        spinningFriction=1.0,
        rollingFriction=0.0,
        restitution=0.0,
        collisionMargin=OBJECT_MARGIN,
        physicsClientId=cid,
    )
    set_model_pose(cid, oid, body, position, orientation)
    return oid


def _inertial_offset(cid, oid):
    info = pb.getDynamicsInfo(oid, -1, physicsClientId=cid)
    return np.array(info[3]), list(info[4])


def set_model_pose(cid, oid, body, position, orientation):
    local_pos, local_orn = _inertial_offset(cid, oid)
    r = rotation.matrix_from_quat(orientation)
    pos = np.asarray(position, dtype=float) + r @ local_pos
    orn = rotation.quat_multiply(orientation, local_orn)
    pb.resetBasePositionAndOrientation(oid, pos.tolist(), orn, physicsClientId=cid)
    pb.resetBaseVelocity(oid, [0, 0, 0], [0, 0, 0], physicsClientId=cid)


def model_pose(cid, oid):
    """The model frame's pose in the world: (position (3,), quaternion [x, y, z, w])."""
    pos, orn = pb.getBasePositionAndOrientation(oid, physicsClientId=cid)
    local_pos, local_orn = _inertial_offset(cid, oid)
    inv = [-local_orn[0], -local_orn[1], -local_orn[2], local_orn[3]]
    q_model = rotation.canonical(rotation.quat_multiply(list(orn), inv))
    r = rotation.matrix_from_quat(q_model)
    return np.array(pos) - r @ local_pos, q_model


def settle(body, orientation, lowest_at, cid, drop=0.005, max_time=6.0):
    """Drop the object from `drop` above the table in `orientation` and let it come to rest.

    lowest_at(q) gives the lowest model-frame vertex height for orientation q (the model origin
    placed at the world origin). Returns the model pose at rest and the time it took (s); rest is
    0.25 s with the centre of mass slower than 1 mm/s and turning slower than 0.02 rad/s.
    """
    _reset_world(cid, settling=True)
    z0 = drop - lowest_at(orientation)
    oid = add_object(cid, body, [0.0, 0.0, z0], orientation)
    still, t = 0.0, 0.0
    while t < max_time:
        pb.stepSimulation(physicsClientId=cid)
        t += SETTLE_TIME_STEP
        v, w = pb.getBaseVelocity(oid, physicsClientId=cid)
        if np.linalg.norm(v) < 1e-3 and np.linalg.norm(w) < 0.02:
            still += SETTLE_TIME_STEP
            if still >= 0.25:
                break
        else:
            still = 0.0
    pos, q = model_pose(cid, oid)
    return pos, q, t


def gripper_frame(approach, closing):
    """The gripper frame's quaternion: x = v_o, z = v_a, y = z x x (docs/PLAN_JSON.md)."""
    z = np.asarray(approach, dtype=float)
    z = z / np.linalg.norm(z)
    x = np.asarray(closing, dtype=float)
    x = x - z * (x @ z)
    x = x / np.linalg.norm(x)
    y = np.cross(z, x)
    return rotation.quat_from_matrix(np.column_stack([x, y, z]))


def _add_gripper(cid, g, start_pos, q):
    """Base (no collision) and two pad boxes on prismatic joints along the base's x (v_o).

    A pad's inner face is at its joint's position: finger a's box lies at x < q_a, finger b's at
    x > q_b. The pad is centred on the grip point along v_a (the planner's contact patch)."""
    w, length = g.pad
    half = [g.thickness / 2, w / 2, length / 2]
    box_a = pb.createCollisionShape(
        pb.GEOM_BOX, halfExtents=half, collisionFramePosition=[-half[0], 0, 0], physicsClientId=cid
    )
    box_b = pb.createCollisionShape(
        pb.GEOM_BOX, halfExtents=half, collisionFramePosition=[half[0], 0, 0], physicsClientId=cid
    )
    gid = pb.createMultiBody(
        baseMass=BASE_MASS,
        baseCollisionShapeIndex=-1,
        basePosition=list(map(float, start_pos)),
        baseOrientation=q,
        linkMasses=[PAD_MASS, PAD_MASS],
        linkCollisionShapeIndices=[box_a, box_b],
        linkVisualShapeIndices=[-1, -1],
        linkPositions=[[0, 0, 0], [0, 0, 0]],
        linkOrientations=[[0, 0, 0, 1], [0, 0, 0, 1]],
        linkInertialFramePositions=[[-half[0], 0, 0], [half[0], 0, 0]],
        linkInertialFrameOrientations=[[0, 0, 0, 1], [0, 0, 0, 1]],
        linkParentIndices=[0, 0],
        linkJointTypes=[pb.JOINT_PRISMATIC, pb.JOINT_PRISMATIC],
        linkJointAxis=[[1, 0, 0], [1, 0, 0]],
        physicsClientId=cid,
    )
    for link in (0, 1):
        pb.changeDynamics(
            gid,
            link,
            lateralFriction=g.mu,
            spinningFriction=PAD_SPIN_LENGTH * g.mu,
            rollingFriction=0.0,
            restitution=0.0,
            jointDamping=0.0,
            physicsClientId=cid,
        )
    # The pads touch neither each other nor the base.
    pb.setCollisionFilterPair(gid, gid, 0, 1, 0, physicsClientId=cid)
    if COUPLED:
        # The jaw's fingers are linked (the 2F-85's one actuator drives both through its
        # linkage): q_a = -q_b. Without this, two independent force-limited pads let a part
        # squeezed along a steep v_o sink through the jaw under its own weight.
        gear = pb.createConstraint(gid, 0, gid, 1, pb.JOINT_GEAR, [1, 0, 0], [0, 0, 0], [0, 0, 0],
                                   physicsClientId=cid)
        pb.changeConstraint(gear, gearRatio=1, maxForce=10000, erp=0.8, physicsClientId=cid)
    anchor = pb.createConstraint(
        gid, -1, -1, -1, pb.JOINT_FIXED, [0, 0, 0], [0, 0, 0], list(map(float, start_pos)),
        childFrameOrientation=q, physicsClientId=cid,
    )
    return gid, anchor


def _drive_jaw(cid, gid, half_opening, force, speed=None):
    for link, sign in ((0, -1.0), (1, 1.0)):
        kwargs = {}
        if speed is not None:
            kwargs["maxVelocity"] = speed
        pb.setJointMotorControl2(
            gid, link, pb.POSITION_CONTROL, targetPosition=sign * half_opening, force=force,
            physicsClientId=cid, **kwargs,
        )


def _touching(cid, gid, oid):
    return tuple(
        len(pb.getContactPoints(gid, oid, linkIndexA=link, physicsClientId=cid)) > 0
        for link in (0, 1)
    )


def lift(body, model_position, model_orientation, gripper, grip, obstacles=(), support_z=0.0,
         cid=None):
    """Execute one grip: start `grip.standoff` back along -v_a with the jaw open, move to the
    grip, close (position control towards closed, force limited to the squeeze), lift 10 cm,
    hold 1 s. Held: the centre of mass rose by more than 8 cm and both pads still touch it."""
    _reset_world(cid, support_z)
    for centre, axes, half in obstacles:
        shape = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=list(half), physicsClientId=cid)
        q_obs = rotation.quat_from_matrix(np.column_stack(axes))
        pb.createMultiBody(0, shape, basePosition=list(centre), baseOrientation=q_obs,
                           physicsClientId=cid)
    oid = add_object(cid, body, model_position, model_orientation)
    com0 = np.array(pb.getBasePositionAndOrientation(oid, physicsClientId=cid)[0])

    va = np.asarray(grip.approach, dtype=float)
    va /= np.linalg.norm(va)
    q = gripper_frame(va, grip.closing)
    g_pos = np.asarray(grip.position, dtype=float)
    start = g_pos - va * grip.standoff
    gid, anchor = _add_gripper(cid, gripper, start, q)
    open_half = min(grip.opening, gripper.max_opening) / 2
    for link, sign in ((0, -1.0), (1, 1.0)):
        pb.resetJointState(gid, link, sign * open_half, physicsClientId=cid)
    _drive_jaw(cid, gid, open_half, gripper.max_force)

    def step(n):
        for _ in range(n):
            pb.stepSimulation(physicsClientId=cid)

    def move(p):
        pb.changeConstraint(anchor, list(map(float, p)), q, maxForce=5000, physicsClientId=cid)

    # Approach at a constant speed.
    n = max(1, int(round(grip.standoff / APPROACH_SPEED / TIME_STEP)))
    for i in range(1, n + 1):
        move(start + (g_pos - start) * (i / n))
        step(1)
    step(int(0.1 / TIME_STEP))
    com1 = np.array(pb.getBasePositionAndOrientation(oid, physicsClientId=cid)[0])
    moved = float(np.linalg.norm(com1 - com0))

    # Close: each pad towards the middle, force-limited: once blocked it squeezes with `squeeze`.
    _drive_jaw(cid, gid, 0.0, grip.squeeze, speed=CLOSE_SPEED)
    step(int(CLOSE_TIME / TIME_STEP))
    touch_closed = _touching(cid, gid, oid)
    z_closed = pb.getBasePositionAndOrientation(oid, physicsClientId=cid)[0][2]

    # Lift with a smooth (cosine) profile, so the acceleration stays below 1 m/s^2.
    n = int(LIFT_TIME / TIME_STEP)
    for i in range(1, n + 1):
        s = (1 - math.cos(math.pi * i / n)) / 2
        move(g_pos + np.array([0, 0, LIFT_HEIGHT * s]))
        step(1)
    step(int(HOLD_TIME / TIME_STEP))

    com2 = np.array(pb.getBasePositionAndOrientation(oid, physicsClientId=cid)[0])
    rise = float(com2[2] - com0[2])
    touching = _touching(cid, gid, oid)
    held = rise > HELD_RISE and all(touching)
    if held:
        detail = ""
    elif not any(touch_closed):
        detail = "the pads closed without touching the object"
    elif not all(touch_closed):
        detail = "only one pad touched the object after closing"
    elif rise <= HELD_RISE and all(touching):
        detail = f"slipped in the pads (rose {rise * 1000:.0f} mm)"
    else:
        detail = f"fell out (rose {rise * 1000:.0f} mm)"
    jaw = [pb.getJointState(gid, link, physicsClientId=cid)[0] for link in (0, 1)]
    return Outcome(
        result="held" if held else "dropped",
        rise=rise,
        touching=touching,
        detail=detail,
        moved_before_close=moved,
        extra={
            "width_closed": float(jaw[1] - jaw[0]),
            "rise_at_close": float(z_closed - com0[2]),
        },
    )
