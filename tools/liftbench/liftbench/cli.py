"""Command line: `python3 tools/liftbench/run.py --set random --first 20` (see --help)."""

import argparse
import json
import math
import sys
import tempfile
import time
from pathlib import Path

from . import bench, objects, sim
from .mesh import fits_opening

DESCRIPTION = """Lift benchmark: settle objects in PyBullet (DIRECT), plan them with `prehensile
plan --batch`, execute every two-finger plan with a free parallel-jaw gripper (approach 60 mm
along v_a, close with the plan's squeeze, lift 10 cm, hold 1 s), and run a naive top-down
heuristic on the same objects. Prints held / dropped / no grip per object and in total, writes a
JSON summary, and exits 1 when a --min-* threshold is not met (2 on bad input)."""


def parse_range(text):
    try:
        a, b = text.split("-")
        return int(a), int(b)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: give A-B, e.g. 0-99") from None


def parser():
    p = argparse.ArgumentParser(prog="liftbench", description=DESCRIPTION)
    p.add_argument("--set", action="append", choices=["random", "reference", "examples"],
                   help="object set (repeat for several; default random): random = "
                   "pybullet_data random_urdfs 000-499 at 10 mm per unit; reference = "
                   "../shared/data/meshes/reference; examples = examples/*.grasp as written, "
                   "planned with the simulated hand (see --example-hand)")
    p.add_argument("--first", type=int, help="random: the first N objects (1..500)")
    p.add_argument("--range", type=parse_range, dest="span",
                   help="random: objects A-B inclusive, within 0-499")
    p.add_argument("--poses", type=int, default=1,
                   help="random and reference: settle each object from this many seeded "
                   "orientations (default 1)")
    p.add_argument("--seed", type=int, default=0, help="seed of the orientations (default 0)")
    p.add_argument("--bin", help="the prehensile binary (default target/release/prehensile, "
                   "else target/debug/prehensile)")
    p.add_argument("--hand", default="robotiq_2f85",
                   help="the simulated hand: every set is planned with it (default "
                   "robotiq_2f85), the examples too unless --example-hand is given")
    p.add_argument("--example-hand",
                   help="plan the examples with this library hand instead of --hand; 'own' "
                   "keeps each example's hand (its three-contact grips are then no grip, the "
                   "simulator closing two pads only)")
    p.add_argument("--out", help="folder for the problems, plans and summary (default: a new "
                   "temporary folder); never inside the repository")
    p.add_argument("--vhacd-cache", help="keep the V-HACD decompositions of the reference and "
                   "example meshes here, to reuse across runs (default OUT/vhacd-cache)")
    p.add_argument("--json", help="write the summary here (default OUT/summary.json)")
    p.add_argument("--min-grip-rate", type=float,
                   help="fail unless the planner grips at least this fraction of the objects "
                   "that fit the opening")
    p.add_argument("--min-hold-rate", type=float,
                   help="fail unless at least this fraction of the planner's grips hold")
    p.add_argument("--min-lift-margin", type=int,
                   help="fail unless planner lifts - heuristic lifts >= this (0: never fewer)")
    p.add_argument("--time-step", type=float, default=sim.TIME_STEP,
                   help=f"simulation time step, s (default 1/480 = {sim.TIME_STEP:.6g})")
    p.add_argument("--solver-iterations", type=int, default=sim.SOLVER_ITERATIONS,
                   help=f"constraint solver iterations a step (default {sim.SOLVER_ITERATIONS})")
    p.add_argument("--quiet", action="store_true", help="totals only, no line per object")
    return p


def main(argv=None):
    args = parser().parse_args(argv)
    sets = args.set or ["random"]
    if (args.first is not None or args.span is not None) and "random" not in sets:
        return fail("--first and --range apply to --set random")
    if args.first is not None and args.span is not None:
        return fail("give --first or --range, not both")
    if args.poses < 1:
        return fail("--poses must be at least 1")
    if not 0 < args.time_step <= 0.01 or args.solver_iterations < 1:
        return fail("--time-step must be in (0, 0.01] s and --solver-iterations at least 1")
    sim.TIME_STEP = args.time_step
    sim.SOLVER_ITERATIONS = args.solver_iterations
    try:
        indices = objects.random_indices(args.first, args.span)
        binary = bench.find_binary(args.bin)
    except (ValueError, FileNotFoundError) as e:
        return fail(str(e))
    root = objects.repo_root()
    out = Path(args.out).resolve() if args.out else Path(tempfile.mkdtemp(prefix="liftbench-"))
    if out == root or root in out.parents:
        return fail(f"--out {out}: inside the repository; give a folder outside it")
    out.mkdir(parents=True, exist_ok=True)
    print(f"liftbench: binary {binary}, output {out}")

    cid = sim.connect()
    records = []
    skipped = []
    timing = {}
    for set_name in sets:
        t0 = time.monotonic()
        try:
            recs, t = run_set(set_name, indices, args, binary, out, cid, skipped)
        except (FileNotFoundError, RuntimeError, ValueError, OSError) as e:
            return fail(f"--set {set_name}: {e}")
        records += recs
        timing[set_name] = {"objects": len(recs), "plan_s": t["plan"],
                            "total_s": time.monotonic() - t0, "settle_s": t["settle"]}

    summary = {
        "schema": bench.SCHEMA,
        "sets": sets,
        "seed": args.seed,
        "poses": args.poses,
        "hand": args.hand,
        "example_hand": args.example_hand or args.hand,
        "binary": binary.name,
        "simulation": {
            "time_step": sim.TIME_STEP, "solver_iterations": sim.SOLVER_ITERATIONS,
            "table_friction": sim.TABLE_FRICTION, "pad_spin_length": sim.PAD_SPIN_LENGTH,
            "approach_standoff": 0.06, "lift": sim.LIFT_HEIGHT, "hold": sim.HOLD_TIME,
            "held_rise": sim.HELD_RISE,
        },
        "fits_definition": "the shorter side of the minimum-area rectangle around the settled "
        "object's footprint (its vertices seen from above) is at most the hand's max opening",
        "totals": bench.totals(records),
        "pose_checks": bench.pose_checks(records),
        "by_set": {s: bench.totals([r for r in records if r["set"] == s]) for s in sets},
        "objects": records,
        "skipped": [{"name": n, "why": w} for n, w in skipped],
    }
    path = Path(args.json) if args.json else out / "summary.json"
    path.write_text(json.dumps(summary, indent=1, sort_keys=True) + "\n")
    print_totals(summary)
    for n, w in skipped:
        print(f"skipped {n}: {w}")
    pc = summary["pose_checks"]
    print(f"pose checks: the plan's object.pose differs from the problem's for "
          f"{pc['object_pose_differs']} objects; its centre of mass for "
          f"{pc['centre_of_mass_differs']}")
    for s, t in timing.items():
        print(f"time {s}: {t['objects']} objects, settle {t['settle_s']:.1f} s, plan "
              f"{t['plan_s']:.1f} s, total {t['total_s']:.1f} s "
              f"({t['total_s'] / max(1, t['objects']):.2f} s per object)")
    print(f"summary: {path}")
    return check(summary["totals"], args)


def run_set(set_name, indices, args, binary, out, cid, skipped):
    folder = out / set_name
    folder.mkdir(parents=True, exist_ok=True)
    cache = Path(args.vhacd_cache) if args.vhacd_cache else out / "vhacd-cache"
    t_settle = 0.0
    if set_name == "examples":
        items = objects.example_items(objects.repo_root() / "examples", cache)
        listing = folder / "batch.txt"
        listing.write_text("\n".join(str(it.example) for it in items) + "\n")
        files = [it.example for it in items]
        # The simulator closes a two-pad jaw of the plan's hand, so both the planner and the
        # heuristic are measured with the hand simulated, unless asked to keep the examples'.
        chosen = args.example_hand or args.hand
        hand = None if chosen == "own" else chosen
    else:
        items = (objects.random_items(indices, skipped) if set_name == "random"
                 else objects.reference_items(cache, skipped=skipped))
        t = time.monotonic()
        items = bench.settle_all(items, args.seed, args.poses, cid, print)
        t_settle = time.monotonic() - t
        listing = bench.write_problems(items, folder, args.hand)
        files = [it.problem for it in items]
        hand = None
    plans, t_plan = bench.plan_batch(binary, listing, files, hand)
    (folder / "plans.jsonl").write_text("".join(json.dumps(p) + "\n" for p in plans))
    fallback_hand = next((p["hand"] for p in plans if p.get("hand")), None)
    records = []
    for it, plan in zip(items, plans):
        rec = {"name": it.name, "set": set_name, "notes": list(it.notes)}
        if set_name == "examples":
            pose = (plan.get("object") or {}).get("pose")
            if not pose:
                rec.update(fits=False, planner={"result": "no_grip", "detail": "plan error: "
                           + str(plan.get("error"))}, heuristic={"result": "no_grip",
                                                                 "detail": "no pose"})
                records.append(rec)
                continue
            it.pose = (pose["position"], pose["orientation"])
            rec["notes"].append("pose from the plan's object.pose")
            if it.own_pose is not None:
                from .rotation import rotation_angle_between

                a = math.degrees(rotation_angle_between(it.own_pose[1], it.pose[1]))
                if a > 0.01:
                    rec["notes"].append(f"the plan's object.pose is {a:.2f} deg from the "
                                        "problem's own pose rpy")
        else:
            rec["plan_pose_error"] = bench.compare_plan_pose(it, plan)
            rec["plan_com_error_mm"] = bench.compare_plan_com(it, plan)
            rec["settle_s"] = round(getattr(it, "settle_time", 0.0), 4)
        rec["pose"] = bench.pose_record(it.pose)
        hand = plan.get("hand") or fallback_hand
        mu = bench.plan_mu(plan) or (1.0 if hand is None else hand.get("friction", 1.0))
        wv = it.world_vertices()
        from .mesh import footprint

        _, _, short, long_ = footprint(wv[:, :2])
        rec["footprint"] = [bench._r(short, 5), bench._r(long_, 5)]
        rec["fits"] = bool(hand is not None and fits_opening(wv, hand["max_opening"]))
        rec["mass"] = bench._r(it.mass, 6)
        rec["material"] = it.material
        rec["mu"] = mu
        rec["planner"] = bench.planner_trial(it, plan, cid)
        if hand is None:
            rec["heuristic"] = {"result": "no_grip", "detail": "no hand data"}
        else:
            rec["heuristic"] = bench.heuristic_trial(it, hand, mu, bench.obstacles_of(plan), cid)
        records.append(rec)
        if not args.quiet:
            print_line(rec)
    return records, {"plan": t_plan, "settle": t_settle}


def print_line(rec):
    p, h = rec["planner"], rec["heuristic"]

    def show(x):
        s = x["result"]
        return s + (f" ({x['detail']})" if x.get("detail") else "")

    fit = "fits" if rec["fits"] else "wide"
    print(f"{rec['name']:<28} {fit} {rec['footprint'][0] * 1000:6.1f} mm  planner: "
          f"{show(p)[:90]}  |  heuristic: {show(h)[:70]}")


def print_totals(summary):
    by_set = summary["by_set"]
    for name, t in by_set.items():
        margin = t["all"]["planner"]["held"] - t["all"]["heuristic"]["held"]
        print(f"set {name}: planner lifts {t['all']['planner']['held']}, heuristic "
              f"{t['all']['heuristic']['held']} (margin {margin:+d}); of those that fit "
              f"{t['fits']['planner']['held']} vs {t['fits']['heuristic']['held']}")
    for scope in ("all", "fits"):
        for who in ("planner", "heuristic"):
            t = summary["totals"][scope][who]
            print(f"total {scope:<4} {who:<9}: {t['objects']} objects, {t['held']} held, "
                  f"{t['dropped']} dropped, {t['no_grip']} no grip; grip rate "
                  f"{_pct(t['grip_rate'])}, hold rate {_pct(t['hold_rate'])}, lifted "
                  f"{_pct(t['lift_rate'])}")


def _pct(x):
    return "-" if x is None else f"{100 * x:.1f}%"


def check(totals, args):
    fails = []
    fit = totals["fits"]["planner"]
    if args.min_grip_rate is not None and (fit["grip_rate"] or 0) < args.min_grip_rate:
        fails.append(f"grip rate {_pct(fit['grip_rate'])} over the objects that fit is below "
                     f"--min-grip-rate {args.min_grip_rate}")
    if args.min_hold_rate is not None and (fit["hold_rate"] or 0) < args.min_hold_rate:
        fails.append(f"hold rate {_pct(fit['hold_rate'])} is below --min-hold-rate "
                     f"{args.min_hold_rate}")
    if args.min_lift_margin is not None:
        margin = totals["all"]["planner"]["held"] - totals["all"]["heuristic"]["held"]
        if margin < args.min_lift_margin:
            fails.append(f"planner lifts - heuristic lifts = {margin}, below "
                         f"--min-lift-margin {args.min_lift_margin}")
    for f in fails:
        print(f"liftbench: FAIL: {f}", file=sys.stderr)
    return 1 if fails else 0


def fail(msg):
    print(f"liftbench: {msg}", file=sys.stderr)
    return 2
