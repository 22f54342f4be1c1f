"""The benchmark's object sets: what each object is, for the planner and for the simulator."""

import contextlib
import csv
import hashlib
import math
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import mesh as meshes
from . import sim

RANDOM_LIMIT = 500  # random_urdfs 500-999 are kept for evaluation: never used here
RANDOM_SCALE = 0.01  # 10 mm per unit
RANDOM_MASS = 0.1  # kg, the mass the random_urdfs URDF files give

# Masses of the YCB objects (Calli et al. 2015, the YCB object set's table), kg; material names
# the friction pair against the pads (rules/materials.facts).
YCB = {
    "ycb_Banana.obj": (0.066, "fruit"),
    "ycb_CrackerBox.obj": (0.411, "paper"),
    "ycb_FoamBrick.obj": (0.028, "plastic"),
    "ycb_Hammer_vhacd.obj": (0.665, "wood"),
    "ycb_MustardBottle.obj": (0.603, "plastic"),
    "ycb_PowerDrill.obj": (0.895, "plastic"),
    "ycb_Scissors.obj": (0.082, "metal"),
    "ycb_TennisBall_vhacd.obj": (0.058, "rubber"),
    "ycb_TomatoSoupCan.obj": (0.349, "metal"),
}
# The trimesh parts have no stated mass: a material, and the mass from its density
# (rules/materials.facts) and the mesh's volume.
TRIMESH = {
    "trimesh_angle_block.STL": "aluminium",
    "trimesh_busted.STL": "plastic",
    "trimesh_featuretype.STL": "aluminium",
    "trimesh_idler_riser.STL": "aluminium",
    "trimesh_plate_holes.STL": "aluminium",
    "trimesh_teapot.stl": "ceramic",
}
DENSITY = {"aluminium": 2700.0, "plastic": 1050.0, "ceramic": 2400.0, "metal": 7850.0}


@dataclass
class Item:
    name: str
    set: str
    pieces: list  # model-frame mesh pieces (vertices in m)
    mass: float
    material: str
    body: sim.Body
    planner_mesh: tuple = None  # (path, scale) the problem file names; None for an example
    example: Path = None  # the example's own problem file
    seed_key: str = ""
    pose: tuple = None  # (position, quaternion) of the model frame, once known
    own_pose: tuple = None  # an example's own `pose rpy(...)`, when it has one
    notes: list = field(default_factory=list)

    def vertices(self):
        return meshes.all_vertices(self.pieces)

    def world_vertices(self, pose=None):
        from . import rotation

        pos, q = pose or self.pose
        return self.vertices() @ rotation.matrix_from_quat(q).T + np.asarray(pos)

    def world_com(self, pose=None):
        from . import rotation

        pos, q = pose or self.pose
        return rotation.matrix_from_quat(q) @ self.body.com + np.asarray(pos)


def repo_root():
    """The repository root: this file is tools/liftbench/liftbench/objects.py."""
    return Path(__file__).resolve().parents[3]


def reference_dir():
    return repo_root().parent / "shared" / "data" / "meshes" / "reference"


def random_indices(first=None, span=None):
    """The random_urdfs indices to use: all of 000-499, the first N, or a range A-B (inclusive).
    Raises ValueError for anything reaching 500-999."""
    if span is not None:
        a, b = span
        if a < 0 or b < a:
            raise ValueError(f"--range {a}-{b}: give A-B with 0 <= A <= B")
        if b >= RANDOM_LIMIT:
            raise ValueError(
                f"--range {a}-{b}: random_urdfs 500-999 are kept for evaluation; use 0-499")
        return list(range(a, b + 1))
    if first is not None:
        if first < 1 or first > RANDOM_LIMIT:
            raise ValueError(
                f"--first {first}: give 1..500 (random_urdfs 500-999 are kept for evaluation)")
        return list(range(first))
    return list(range(RANDOM_LIMIT))


def _mesh_body(shape, pieces, mass):
    _, com, inertia = meshes.mass_properties(pieces)
    return sim.Body(shape=shape, mass=mass, com=com, inertia=inertia)


def random_items(indices, skipped=None):
    """The random_urdfs objects; one whose mesh cannot be used is left out and listed in
    `skipped` as (name, why)."""
    import pybullet_data

    root = Path(pybullet_data.getDataPath()) / "random_urdfs"
    items = []
    for i in indices:
        if not 0 <= i < RANDOM_LIMIT:
            raise ValueError(f"random_urdfs {i:03d} is kept for evaluation")
        obj = root / f"{i:03d}" / f"{i:03d}.obj"
        try:
            pieces = meshes.load(obj, RANDOM_SCALE)
        except meshes.MeshError as e:
            if skipped is None:
                raise
            skipped.append((f"random_{i:03d}", str(e)))
            continue
        # The OBJ's `o` groups are already convex pieces: the simulator's hulls are the mesh.
        body = _mesh_body(("mesh", obj, RANDOM_SCALE), pieces, RANDOM_MASS)
        items.append(Item(name=f"random_{i:03d}", set="random", pieces=pieces, mass=RANDOM_MASS,
                          material="plastic", body=body, planner_mesh=(obj, RANDOM_SCALE),
                          seed_key=f"random_{i:03d}"))
    return items


def reference_items(cache_dir, log=print, skipped=None):
    """The YCB and trimesh meshes of ../shared/data/meshes/reference, scaled as MANIFEST.tsv
    says. The simulator gets a V-HACD decomposition of each (PyBullet would otherwise collide
    with one convex hull), computed once into `cache_dir`; the planner gets the mesh itself."""
    ref = reference_dir()
    manifest = ref / "MANIFEST.tsv"
    if not manifest.exists():
        raise FileNotFoundError(f"{manifest}: the reference meshes are not beside the repository")
    rows = list(csv.DictReader(manifest.open(), delimiter="\t"))
    cache_dir = Path(cache_dir)
    cache_dir.mkdir(parents=True, exist_ok=True)
    items = []
    for row in rows:
        f = row["file"]
        scale = float(row["scale_to_m"])
        path = ref / f
        try:
            pieces = meshes.load(path, scale)
        except meshes.MeshError as e:
            if skipped is None:
                raise
            skipped.append((Path(f).stem, str(e)))
            continue
        if f in YCB:
            mass, material = YCB[f]
        else:
            material = TRIMESH.get(f, "plastic")
            vol, _, _ = meshes.mass_properties(pieces)
            mass = vol * DENSITY[material]
        sim_file = simulator_mesh(path, cache_dir, log)
        body = _mesh_body(("mesh", sim_file, scale), pieces, mass)
        items.append(Item(name=Path(f).stem, set="reference", pieces=pieces, mass=mass,
                          material=material, body=body, planner_mesh=(path, scale),
                          seed_key=f"reference_{f}"))
    return items


@contextlib.contextmanager
def _quiet_stdout():
    """V-HACD prints its progress from C; keep it out of the benchmark's output."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 1)
            yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def simulator_mesh(path, cache_dir, log=print):
    """The mesh file the simulator collides with: the file itself when its `o` groups are
    already convex pieces (a V-HACD output), else its V-HACD decomposition (PyBullet's vhacd,
    default parameters), computed once into `cache_dir` (in the mesh's own units)."""
    import pybullet as pb

    path = Path(path)
    if "_vhacd" in path.stem:
        return path
    cache_dir = Path(cache_dir)
    cache_dir.mkdir(parents=True, exist_ok=True)
    key = hashlib.sha256(path.read_bytes()).hexdigest()[:16]
    out = cache_dir / f"{path.stem}.{key}.vhacd.obj"
    if not out.exists():
        src = cache_dir / f"{path.stem}.{key}.source.obj"
        meshes.write_obj(src, meshes.load(path, 1.0))
        log(f"  V-HACD {path.name} (once, into {cache_dir})")
        tmp = out.with_suffix(".partial")
        with _quiet_stdout():
            pb.vhacd(str(src), str(tmp), str(cache_dir / "vhacd.log"))
        if not tmp.exists():
            raise RuntimeError(f"{path}: V-HACD wrote nothing (see {cache_dir / 'vhacd.log'})")
        tmp.rename(out)
    return out


def primitive_pieces(shape):
    """Surface points of a primitive (model frame) as one piece, for its lowest point and
    footprint; triangles are not needed for those and are left empty."""
    kind = shape[0]
    if kind == "box":
        hx, hy, hz = shape[1]
        v = np.array([[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1)
                      for sz in (-1, 1)])
    elif kind == "cylinder":
        r, h = shape[1], shape[2]
        a = np.linspace(0, 2 * math.pi, 128, endpoint=False)
        ring = np.column_stack([r * np.cos(a), r * np.sin(a)])
        v = np.vstack([np.column_stack([ring, np.full(len(a), z)]) for z in (-h / 2, h / 2)])
    elif kind == "sphere":
        r = shape[1]
        n = 2000
        k = np.arange(n) + 0.5
        phi = np.arccos(1 - 2 * k / n)
        th = math.pi * (1 + 5**0.5) * k
        v = r * np.column_stack([np.cos(th) * np.sin(phi), np.sin(th) * np.sin(phi), np.cos(phi)])
    else:
        raise ValueError(kind)
    return [(v, np.zeros((0, 3), dtype=np.int64))]


def primitive_inertia(shape):
    """Inertia per unit mass about the centre (model frame)."""
    kind = shape[0]
    if kind == "box":
        a, b, c = (2 * h for h in shape[1])
        return np.diag([(b * b + c * c) / 12, (a * a + c * c) / 12, (a * a + b * b) / 12])
    if kind == "cylinder":
        r, h = shape[1], shape[2]
        side = (3 * r * r + h * h) / 12
        return np.diag([side, side, r * r / 2])
    r = shape[1]
    return np.eye(3) * 0.4 * r * r


def example_items(folder, cache_dir, log=print):
    from . import problems

    items = []
    for path in sorted(Path(folder).glob("*.grasp")):
        obj = problems.read_object(path)
        shape = obj["shape"]
        if shape[0] == "mesh":
            pieces = meshes.load(shape[1], shape[2])
            vol, com, inertia = meshes.mass_properties(pieces)
            shape = ("mesh", simulator_mesh(shape[1], cache_dir, log), shape[2])
        else:
            pieces = primitive_pieces(shape)
            vol, com, inertia = None, np.zeros(3), primitive_inertia(shape)
        mass = obj["mass"]
        if mass is None:
            if vol is None:
                raise problems.ProblemError(f"{path}: no mass (the benchmark needs one)")
            mass = vol * DENSITY.get(obj["material"], 1000.0)
        body = sim.Body(shape=shape, mass=mass, com=com, inertia=inertia)
        it = Item(name=path.stem, set="examples", pieces=pieces, mass=mass,
                  material=obj["material"] or "", body=body, example=path.resolve(),
                  seed_key=f"examples_{path.name}")
        it.own_pose = obj.get("pose")
        items.append(it)
    return items
