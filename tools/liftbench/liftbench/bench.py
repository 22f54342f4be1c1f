"""The benchmark: settle, write problems, plan them in one batch, simulate, count."""

import copy
import json
import math
import os
import random
import subprocess
import time
from pathlib import Path

import numpy as np

from . import mesh as meshes
from . import problems, rotation, sim

SCHEMA = "prehensile.liftbench/1"
HEURISTIC_SAFETY = 2.0  # the heuristic squeezes m g S / (2 mu), the planner's default S
HEURISTIC_TIP_CLEARANCE = 0.002  # fingertips 2 mm above the table


def find_binary(explicit=None):
    """--bin, else target/release/prehensile, else target/debug/prehensile."""
    from .objects import repo_root

    if explicit:
        p = Path(explicit)
        if not p.is_file():
            raise FileNotFoundError(f"--bin {explicit}: no such file")
        return p
    for kind in ("release", "debug"):
        p = repo_root() / "target" / kind / "prehensile"
        if p.is_file():
            return p
    raise FileNotFoundError(
        "no prehensile binary in target/release or target/debug: run `cargo build --release` "
        "or give --bin PATH")


def settle_all(items, seed, poses, cid, log):
    """Each object dropped from `poses` seeded random orientations and let come to rest. The
    rest pose is moved so the lowest vertex is on the table (z = 0) and the centre of mass is over
    the origin, as the planner would place it; returned as (item, pose text) pairs."""
    out = []
    for item in items:
        for k in range(poses):
            rng = random.Random(f"{seed}:{item.seed_key}:{k}")
            q0 = rotation.random_quat(rng)
            verts = item.vertices()

            def lowest_at(q, verts=verts):
                return float((verts @ rotation.matrix_from_quat(q).T)[:, 2].min())

            _, q, t = sim.settle(item.body, q0, lowest_at, cid)
            r = rotation.matrix_from_quat(q)
            com = r @ item.body.com
            pos = [-com[0], -com[1], -lowest_at(q)]
            text = problems.pose_text(pos, q)
            it = copy.copy(item)
            it.notes = list(item.notes)
            if poses > 1:
                it.name = f"{item.name}_p{k}"
            # The simulator starts from what the problem file says, rounding included.
            it.pose = problems.parse_pose(text)
            it.settle_time = t
            if t >= 6.0 - 1e-9:
                it.notes.append("did not come to rest within 6 s of settling")
            out.append(it)
    return out


def write_problems(items, folder, hand):
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    lines = []
    for it in items:
        path = folder / f"{it.name}.grasp"
        problems.write_problem(path, it.name, it.planner_mesh[0], it.planner_mesh[1],
                               it.pose[0], it.pose[1], it.mass, it.material, problems.TASK, hand)
        it.problem = path
        lines.append(path.name)
    listing = folder / "batch.txt"
    listing.write_text("# written by tools/liftbench\n" + "\n".join(lines) + "\n")
    return listing


def plan_batch(binary, listing, files, hand=None):
    """`prehensile plan --batch LIST --format json`: one plan (a dict) per file, in order."""
    cmd = [str(binary), "plan", "--batch", str(listing), "--format", "json"]
    if hand:
        cmd += ["--hand", hand]
    t = time.monotonic()
    run = subprocess.run(cmd, capture_output=True, text=True)
    elapsed = time.monotonic() - t
    plans = [json.loads(line) for line in run.stdout.splitlines() if line.strip()]
    if len(plans) != len(files):
        raise RuntimeError(
            f"{' '.join(cmd)}: {len(plans)} plans for {len(files)} files (exit {run.returncode})"
            f"\n{run.stderr.strip()}")
    for f, p in zip(files, plans):
        if Path(p.get("file", "")).name != Path(f).name:
            raise RuntimeError(f"batch output out of order: {p.get('file')} for {f}")
    return plans, elapsed


def gripper_of(hand_json, mu):
    return sim.Gripper(pad=tuple(hand_json["pad"]), thickness=hand_json["finger"][2],
                       max_opening=hand_json["max_opening"], max_force=hand_json["max_force"],
                       mu=mu)


def plan_mu(plan):
    settings = plan.get("settings") or {}
    if settings.get("mu") is not None:
        return settings["mu"]
    return (plan.get("hand") or {}).get("friction")


def obstacles_of(plan):
    drawing = plan.get("drawing") or {}
    return [(o["centre"], o["axes"], o["half_extents"]) for o in drawing.get("obstacles") or []]


def planner_trial(item, plan, cid):
    """Simulate the plan's grip when it is a two-finger one; else a `no_grip` record."""
    status = plan.get("status")
    if status == "error":
        return {"result": "no_grip", "detail": f"plan error: {plan.get('error')}"}
    gt = plan.get("grasp_type") or {}
    kind = (gt.get("realisation") or {}).get("kind")
    rec = {"grasp_type": gt.get("node"), "kind": kind}
    grip = plan.get("grip")
    if status != "ok" or grip is None or kind != "two_finger":
        why = plan.get("reason") or (f"a {kind} grasp, not two fingers" if kind else "no grip")
        rec.update(result="no_grip", detail=why)
        return rec
    hand = plan["hand"]
    g = gripper_of(hand, plan_mu(plan))
    squeeze = min(grip["force"], hand["max_force"])
    target = sim.Grip(position=np.array(grip["position"]), approach=np.array(grip["approach"]),
                      closing=np.array(grip["closing"]),
                      opening=grip.get("pre_grasp_width") or hand["max_opening"],
                      squeeze=squeeze)
    out = sim.lift(item.body, item.pose[0], item.pose[1], g, target, obstacles_of(plan),
                   support_z=0.0, cid=cid)
    rec.update(_grip_record(target, grip["width"]), **_outcome_record(out))
    return rec


def heuristic_grip(item, hand, mu):
    """Top-down at the centroid, closing across the narrower side of the footprint's
    minimum-area rectangle, fingertips 2 mm above the table; None when it does not fit."""
    wv = item.world_vertices()
    _, short_axis, short, _ = meshes.footprint(wv[:, :2])
    if short > hand["max_opening"]:
        return None, short
    com = item.world_com()
    pad_len = hand["pad"][1]
    z = float(wv[:, 2].min()) + HEURISTIC_TIP_CLEARANCE + pad_len / 2
    squeeze = min(item.mass * sim.GRAVITY * HEURISTIC_SAFETY / (2 * mu), hand["max_force"])
    return sim.Grip(position=np.array([com[0], com[1], z]), approach=np.array([0.0, 0.0, -1.0]),
                    closing=np.array([short_axis[0], short_axis[1], 0.0]),
                    opening=hand["max_opening"], squeeze=squeeze), short


def heuristic_trial(item, hand, mu, obstacles, cid):
    target, short = heuristic_grip(item, hand, mu)
    if target is None:
        return {"result": "no_grip",
                "detail": f"footprint {short * 1000:.1f} mm across: wider than the opening"}
    out = sim.lift(item.body, item.pose[0], item.pose[1], gripper_of(hand, mu), target,
                   obstacles, support_z=0.0, cid=cid)
    return {**_grip_record(target, None), **_outcome_record(out)}


def _r(x, digits=6):
    return None if x is None else float(f"{x:.{digits}g}")


def _vec(v):
    return [_r(c) for c in v]


def _grip_record(target, width):
    rec = {"position": _vec(target.position), "approach": _vec(target.approach),
           "closing": _vec(target.closing), "opening": _r(target.opening),
           "squeeze": _r(target.squeeze)}
    if width is not None:
        rec["width"] = _r(width)
    return rec


def _outcome_record(out):
    return {"result": out.result, "detail": out.detail, "rise": _r(out.rise, 4),
            "touching": list(out.touching), "pushed_in_approach": _r(out.moved_before_close, 3),
            "width_closed": _r(out.extra["width_closed"], 4)}


def pose_record(pose):
    pos, q = pose
    return {"position": _vec(pos), "rpy_deg": [_r(math.degrees(a), 9)
                                               for a in rotation.rpy_from_quat(q)],
            "quaternion": _vec(q)}


def compare_plan_pose(item, plan):
    """How far the plan's object.pose is from the pose the problem states (angle, offset)."""
    pose = (plan.get("object") or {}).get("pose")
    if not pose:
        return None
    angle = rotation.rotation_angle_between(pose["orientation"], item.pose[1])
    offset = float(np.linalg.norm(np.array(pose["position"]) - np.asarray(item.pose[0])))
    return {"angle_deg": _r(math.degrees(angle), 4), "offset_mm": _r(offset * 1000, 4)}


def compare_plan_com(item, plan):
    """How far (mm) the plan's centre of mass is from where the problem's pose puts the mesh's:
    a check, independent of object.pose, that the planner read the pose as written."""
    com = (plan.get("object") or {}).get("centre_of_mass")
    if not com:
        return None
    return _r(float(np.linalg.norm(np.array(com) - item.world_com())) * 1000, 4)


def pose_checks(records):
    """Objects whose plan disagrees with the problem's pose: object.pose off by more than
    0.1 deg or 0.1 mm, and the centre of mass off by more than 0.5 mm."""
    pose = [r["name"] for r in records if r.get("plan_pose_error")
            and (r["plan_pose_error"]["angle_deg"] > 0.1 or r["plan_pose_error"]["offset_mm"] > 0.1)]
    com = [r["name"] for r in records if (r.get("plan_com_error_mm") or 0) > 0.5]
    return {"object_pose_differs": len(pose), "centre_of_mass_differs": len(com),
            "centre_of_mass_differs_names": com[:20]}


def tally(records, key):
    c = {"held": 0, "dropped": 0, "no_grip": 0}
    for r in records:
        c[r[key]["result"]] += 1
    n = len(records)
    grips = c["held"] + c["dropped"]
    return {**c, "objects": n,
            "grip_rate": _r(grips / n, 4) if n else None,
            "hold_rate": _r(c["held"] / grips, 4) if grips else None,
            "lift_rate": _r(c["held"] / n, 4) if n else None}


def totals(records):
    fit = [r for r in records if r["fits"]]
    return {
        "all": {"planner": tally(records, "planner"), "heuristic": tally(records, "heuristic")},
        "fits": {"planner": tally(fit, "planner"), "heuristic": tally(fit, "heuristic")},
    }
