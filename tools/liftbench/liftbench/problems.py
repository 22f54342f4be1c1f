"""Problems in the grasp language (README.md, docs/LANGUAGE.md): writing the benchmark's, and
reading the little of an example's object block that the simulator needs."""

import math
import re
from pathlib import Path

from . import rotation

LENGTH = {"um": 1e-6, "mm": 1e-3, "cm": 1e-2, "dm": 0.1, "m": 1.0, "km": 1e3, "inch": 0.0254,
          "ft": 0.3048}
MASS = {"mg": 1e-6, "g": 1e-3, "kg": 1.0, "t": 1e3, "lb": 0.45359237, "oz": 0.028349523125}


class ProblemError(Exception):
    pass


def pose_text(position, quat):
    """`pose rpy(...)` for a model frame at `position` (m) turned by `quat`, in URDF's rpy."""
    roll, pitch, yaw = rotation.rpy_from_quat(quat)
    x, y, z = (c * 1000 for c in position)
    return (
        f"pose rpy(roll: {math.degrees(roll):.9f} deg, pitch: {math.degrees(pitch):.9f} deg, "
        f"yaw: {math.degrees(yaw):.9f} deg, at: [{x:.6f} mm, {y:.6f} mm, {z:.6f} mm])"
    )


def parse_pose(text):
    """(position (m), quaternion) of a `pose rpy(...)`, as `pose_text` writes it."""
    m = re.search(r"pose\s+rpy\((.*?)\)\s*$", text, re.S | re.M)
    if not m:
        return [0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]
    args = m.group(1)
    angles = {}
    for key in ("roll", "pitch", "yaw"):
        a = re.search(rf"{key}:\s*(-?[\d.eE+-]+)\s*(deg|rad)", args)
        angles[key] = 0.0 if not a else (
            math.radians(float(a.group(1))) if a.group(2) == "deg" else float(a.group(1)))
    at = re.search(r"at:\s*\[([^\]]*)\]", args)
    pos = [0.0, 0.0, 0.0]
    if at:
        pos = [length(part) for part in at.group(1).split(",")]
    return pos, rotation.quat_from_rpy(angles["roll"], angles["pitch"], angles["yaw"])


def write_problem(path, name, mesh_path, scale_m, position, quat, mass, material, task, hand):
    """A problem file for one settled mesh on a table at z = 0."""
    mesh = Path(mesh_path).resolve()
    text = f"""// Written by tools/liftbench: {name}, settled in PyBullet.
object {ident(name)} {{
  mesh "{mesh.as_posix()}"
  scale {scale_m * 1000:.9g} mm
  {pose_text(position, quat)}
  mass {mass * 1000:.9g} g
  material {material}
}}

{task}

hand {hand}

scene table {{
  support: plane(z: 0 mm)
}}
"""
    Path(path).write_text(text)


TASK = """task lift {
  force: low
  dexterity: 20%
  sensitivity: 20%
  acceleration: 1 m/s^2
  lift: true
}"""


def ident(name):
    """A name the grammar takes as an identifier."""
    s = re.sub(r"[^A-Za-z0-9_]", "_", name)
    return s if s[:1].isalpha() else "o_" + s


def length(text):
    return _quantity(text, LENGTH, "length")


def mass(text):
    return _quantity(text, MASS, "mass")


def _quantity(text, units, what):
    m = re.fullmatch(r"\s*(-?[\d.]+(?:[eE][+-]?\d+)?)\s*([A-Za-z]+)\s*", text)
    if not m or m.group(2) not in units:
        raise ProblemError(f"not a {what} this reader knows: {text.strip()!r}")
    return float(m.group(1)) * units[m.group(2)]


def _strip_comments(text):
    return re.sub(r"//[^\n]*", "", text)


def read_object(path):
    """The object block of an example: its shape (a primitive or a mesh, in the model frame),
    mass and material. Returns a dict with `shape` as sim.Body wants it, `mesh` (path, scale) for
    a mesh, `mass` (kg or None) and `material`."""
    text = _strip_comments(Path(path).read_text())
    m = re.search(r"\bobject\s+\w+(?:\s+\"[^\"]*\")?\s*\{(.*?)\n\}", text, re.S)
    if not m:
        raise ProblemError(f"{path}: no object block")
    body = m.group(1)
    out = {"mass": None, "material": None, "mesh": None}
    mm = re.search(r"\bmass\s+([^\n]+)", body)
    if mm:
        out["mass"] = mass(mm.group(1))
    mat = re.search(r"\bmaterial\s+(\w+)", body)
    if mat:
        out["material"] = mat.group(1)
    if re.search(r"\bpose\s+rpy", body):
        out["pose"] = parse_pose(body)
    mesh = re.search(r"\bmesh\s+\"([^\"]+)\"", body)
    if mesh:
        sc = re.search(r"\bscale\s+([^\n]+)", body)
        scale = length(sc.group(1)) if sc else 1.0
        out["mesh"] = ((Path(path).parent / mesh.group(1)).resolve(), scale)
        out["shape"] = ("mesh", out["mesh"][0], scale)
        return out
    shape = re.search(r"\bshape\s+(\w+)\((.*?)\)\s*$", body, re.M)
    if not shape:
        raise ProblemError(f"{path}: the object has neither a mesh nor a shape")
    kind, args = shape.group(1), shape.group(2)

    def arg(key):
        a = re.search(rf"\b{key}:\s*([^,\]]+)", args)
        if not a:
            raise ProblemError(f"{path}: {kind} without {key}")
        return length(a.group(1))

    if kind == "box":
        size = re.search(r"size:\s*\[([^\]]*)\]", args)
        if not size:
            raise ProblemError(f"{path}: box without size")
        out["shape"] = ("box", [length(s) / 2 for s in size.group(1).split(",")])
    elif kind == "cylinder":
        out["shape"] = ("cylinder", arg("diameter") / 2, arg("length"))
    elif kind == "sphere":
        out["shape"] = ("sphere", arg("diameter") / 2)
    else:
        raise ProblemError(f"{path}: the benchmark does not simulate a {kind}")
    return out
