#!/usr/bin/env python3
"""How well the rule base agrees with observed human grasps (the Yale calibration table).

Two commands, standard library only:

  agree.py tree      [--folds 5]
      The reference figure: a decision tree on a person's criteria (what the task is, what form
      the part has), each leaf ranking the Feix grasps most observed in it. Fitted on the whole
      table and cross-validated by object (every row of an object in one fold).

  agree.py rules     [--bin PATH] [--kb DIR] [--map FILE|builtin] [--merge-feix] [--rows]
      The rule base itself: each row becomes a problem file through the column mapping that
      `prehensile evaluate` reads (tests/data/human/yale_calibration.map.json; `builtin` is this
      script's own: no shape for a floppy part, `rigidity` stated), `prehensile choose` ranks the
      grasps, and the ranking is compared with the observations. Cutkosky 1-16 are read as Feix
      1-16 (DOMAIN.md: one to one); `--merge-feix` adds the Feix-only grasps, each with the MYCIN
      combination of the `suggest feix.X` evidence that fired (an estimate of ranking in Feix).

Figures (rows with at least --min-observations, default 5): `covered` is the share of all
observations that the first choice accounts for (pooled over rows), `per-row` the mean of each
row's share, `observed` the share of rows whose first choice was observed at all, `top3` the
share of rows whose most frequent grasp is among the first three.

The table is ../shared/data/human-grasps/yale_calibration.csv beside the repository (Bullock, Feix
& Dollar, IJRR 34(3) 2015, as revised by Li, Tan & He, MagicHand, ICRA 2020); this script keeps
no copy of it. `prehensile evaluate` is the measure of truth once it exists; this is the quick
stand-in used while writing rules/human.rules.
"""

import argparse
import collections
import csv
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TABLE = os.path.join(ROOT, "..", "shared", "data", "human-grasps", "yale_calibration.csv")

# The dataset's spellings (its README) to Feix numbers (DOMAIN.md section 1).
FEIX = {
    "large diameter": 1, "small diameter": 2, "medium wrap": 3, "adducted thumb": 4,
    "light tool": 5, "thumb-4 finger": 6, "thumb-3 finger": 7, "thumb-2 finger": 8,
    "thumb-index finger": 9, "power disk": 10, "power sphere": 11, "precision disk": 12,
    "precision sphere": 13, "tripod": 14, "fixed hook": 15, "lateral pinch": 16,
    "index finger extension": 17, "extension type": 18, "distal type": 19,
    "writing tripod": 20, "tripod variation": 21, "parallel extension": 22, "adduction": 23,
    "tip pinch": 24, "lateral tripod": 25, "sphere-4 finger": 26, "quadpod": 27,
    "sphere-3 finger": 28, "stick": 29, "palmar": 30, "ring": 31, "ventral": 32,
    "inferior pincer": 33,
}
NAME = {v: k for k, v in FEIX.items()}

# Task groups as the rules' actions (task.action): the verb of the group; a group not listed
# loses its "ing".
ACTION = {
    "picking up": "pick", "talking on phone": "call", "hoding towel": "hold", "dumping out": "dump",
    "starting car": "start", "arranging": "arrange", "moving": "move", "disposing": "dispose",
    "pushing": "push", "wiping": "wipe", "cleaning": "clean", "adjusting": "adjust",
    "aiming": "aim", "opening": "open", "pulling": "pull", "carrying": "carry", "folding": "fold",
    "drying": "dry", "closing": "close", "removing": "remove", "spraying": "spray",
    "mopping": "mop", "vacuuming": "vacuum", "putting": "put", "setting": "lay",
    "rinsing": "rinse", "washing": "wash", "calling": "call", "writing": "write",
    "hanging": "hang", "pinching": "pinch", "drinking": "drink", "using": "use",
    "lifting": "lift", "drilling": "drill", "scrubbing": "scrub", "measuring": "measure",
    "plugging": "plug", "eating": "eat", "cranking": "crank", "squeezing": "squeeze",
    "oiling": "oil", "sanding": "sand", "sawing": "saw", "applying": "apply",
    "blowing": "blow", "turning": "turn", "holding": "hold", "screwing": "screw",
    "unscrewing": "unscrew", "brushing": "brush", "loosening": "loosen", "inspecting": "inspect",
}


def action_of(group):
    if group in ACTION:
        return ACTION[group]
    word = group.split()[0]
    return word[:-3] if word.endswith("ing") else word


def load(path, min_obs):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            r["n"] = int(r["n"])
            if r["n"] < min_obs:
                continue
            r["dist"] = {}
            for kv in r["grasps"].split(";"):
                k, v = kv.rsplit(":", 1)
                r["dist"][k] = int(v)
            for k in ("a_cm", "b_cm", "c_cm", "mass_g"):
                r[k] = float(r[k])
            r["cls"] = max(
                (kv.rsplit(":", 1) for kv in r["class"].split(";")), key=lambda kv: int(kv[1])
            )[0]
            r["load"] = max(
                (kv.rsplit(":", 1) for kv in r["force"].split(";")), key=lambda kv: int(kv[1])
            )[0]
            r["majority"] = max(r["dist"], key=lambda g: (r["dist"][g], -FEIX.get(g, 99)))
            rows.append(r)
    return rows


def figures(rows, ranking):
    """ranking: row index -> list of dataset grasp names, best first."""
    total = sum(r["n"] for r in rows)
    covered = per_row = observed = top3 = 0.0
    for i, r in enumerate(rows):
        rank = ranking[i]
        first = rank[0] if rank else None
        c = r["dist"].get(first, 0)
        covered += c
        per_row += c / r["n"]
        observed += c > 0
        top3 += r["majority"] in rank[:3]
    k = len(rows)
    return {
        "covered": covered / total,
        "per_row": per_row / k,
        "observed": observed / k,
        "top3": top3 / k,
    }


def show(label, f):
    print(
        f"{label:28} covered {f['covered']:6.1%}  per-row {f['per_row']:6.1%}  "
        f"observed {f['observed']:6.1%}  top3 {f['top3']:6.1%}"
    )


def folds_of(rows, k):
    objects = sorted(set(r["object"] for r in rows))
    return {o: i % k for i, o in enumerate(objects)}


# ---- the person's decision tree ------------------------------------------------------------

WIPE = {"wiping", "cleaning", "washing", "drying", "scrubbing", "rinsing", "sanding", "mopping",
        "vacuuming", "dusting", "sweeping"}
AIM = {"aiming", "spraying", "oiling", "applying", "pouring", "blowing"}
TURN = {"turning", "screwing", "unscrewing", "opening", "closing", "adjusting", "loosening",
        "cranking"}
PUSHPULL = {"pushing", "pulling"}


def form(r):
    """The part's form as the rules derive it (shape.rules, size.rules; the human fist 85 mm)."""
    a, b, c = r["a_cm"], r["b_cm"], r["c_cm"]
    if r["rigidity"] == "floppy" or a <= 0:
        return "floppy"
    flat = c <= 0.4 * b
    if flat and c <= 0.6:
        return "sheet"
    if flat and a < 2.5 * b:
        return "plate"
    if a <= 1.3 * b:
        return "compact"
    return "thin" if b < 0.3 * 8.5 else "handle" if b < 0.6 * 8.5 else "thick"


def task(r):
    t = r["task_group"]
    if t == "writing":
        return "write"
    for name, groups in (("wipe", WIPE), ("aim", AIM), ("turn", TURN), ("pushpull", PUSHPULL)):
        if t in groups:
            return name
    return "hold" if r["cls"] == "hold" else "use"


def leaf_rank(rows):
    """Feix grasps by pooled observations, then the majorities of the rows not yet covered."""
    pooled = collections.Counter()
    for r in rows:
        pooled.update(r["dist"])
    rank = [max(sorted(pooled), key=lambda g: pooled[g])]
    for _ in range(2):
        rest = collections.Counter(r["majority"] for r in rows if r["majority"] not in rank)
        if not rest:
            rest = collections.Counter({g: c for g, c in pooled.items() if g not in rank})
        if not rest:
            break
        rank.append(max(sorted(rest), key=lambda g: (rest[g], pooled[g])))
    return rank


def fit_tree(rows):
    levels = []
    for key in (lambda r: (task(r), form(r)), task):
        groups = collections.defaultdict(list)
        for r in rows:
            groups[key(r)].append(r)
        levels.append((key, {k: leaf_rank(v) for k, v in groups.items()}))
    fallback = leaf_rank(rows)

    def predict(r):
        for key, table in levels:
            if key(r) in table:
                return table[key(r)]
        return fallback

    return predict, levels[0][1]


def cmd_tree(args):
    rows = load(args.table, args.min_observations)
    predict, leaves = fit_tree(rows)
    print(f"{len(rows)} rows, {sum(r['n'] for r in rows)} observations, "
          f"{len(set(r['object'] for r in rows))} objects")
    show("tree, fitted", figures(rows, [predict(r) for r in rows]))
    fold = folds_of(rows, args.folds)
    held = [None] * len(rows)
    for k in range(args.folds):
        p, _ = fit_tree([r for r in rows if fold[r["object"]] != k])
        for i, r in enumerate(rows):
            if fold[r["object"]] == k:
                held[i] = p(r)
    show(f"tree, {args.folds}-fold by object", figures(rows, held))
    # Each leaf with the counts a rule's rationale quotes: observations of each ranked grasp
    # out of all observations in the leaf, and in how many rows it is the majority.
    groups = collections.defaultdict(list)
    for r in rows:
        groups[(task(r), form(r))].append(r)
    for k in sorted(leaves):
        rs = groups[k]
        total = sum(r["n"] for r in rs)
        pooled = collections.Counter()
        for r in rs:
            pooled.update(r["dist"])
        parts = [
            f"{g} {pooled[g]}/{total} (majority in {sum(r['majority'] == g for r in rs)})"
            for g in leaves[k]
        ]
        print(f"  {k[0]:8} {k[1]:8} {len(rs):3} rows, {len(set(r['object'] for r in rs)):2} "
              f"objects: {'; '.join(parts)}")


# ---- the rule base through the binary --------------------------------------------------------

def problem(r, mapping=None):
    """A row as a problem file: the human hand, the part as a primitive of its size."""
    if mapping is not None:
        return mapped_problem(r, mapping)
    a, b, c = (10 * r[k] for k in ("a_cm", "b_cm", "c_cm"))
    lines = [f'object row "{r["object"]}" {{']
    if r["rigidity"] == "floppy" or a <= 0:
        # No shape of its own: only what is known is stated.
        pass
    elif r["type"] == "sphere":
        lines.append(f"  shape sphere(diameter: {a:g} mm)")
    elif r["type"] in ("cylinder", "cubic cylinder") and abs(b - c) < 1e-9:
        lines.append(f"  shape cylinder(diameter: {b:g} mm, length: {a:g} mm)")
    elif r["type"] == "disk":
        lines.append(f"  shape cylinder(diameter: {a:g} mm, length: {c:g} mm)")
    else:
        lines.append(f"  shape box(size: [{a:g} mm, {b:g} mm, {c:g} mm])")
    lines.append(f"  mass {r['mass_g']:g} g")
    lines.append(f"  rigidity: {r['rigidity']}")
    if r["rigidity"] == "fragile":
        lines.append("  fragile: true")
    lines.append("}")
    force = "medium" if r["load"] == "interaction" else "low"
    dex = {"hold": 20, "use": 40, "feel": 40}[r["cls"]]
    sens = {"hold": 20, "use": 30, "feel": 70}[r["cls"]]
    lines += [
        "task t {",
        f"  action: {action_of(r['task_group'])}",
        f"  force: {force}",
        f"  dexterity: {dex}%",
        f"  sensitivity: {sens}%",
        "}",
        "hand human",
    ]
    return "\n".join(lines) + "\n"


def mapped_problem(r, mapping):
    """The row's problem as `prehensile evaluate` writes it from a column-mapping file
    (src/evaluation/mapping.rs: entries in order where their `when` holds, later slots win)."""
    columns = dict(r)
    columns["class"], columns["force"] = r["cls"], r["load"]

    def slots(entries):
        out = {}
        for e in entries:
            if all(
                columns.get(col) in (want if isinstance(want, list) else [want])
                for col, want in e.get("when", {}).items()
            ):
                out.update(e.get("set", {}))
        # A null removes the slot (the floppy parts' shape), as mapping.rs reads it.
        return dict(sorted((k, v) for k, v in out.items() if v is not None))

    def num(x):
        return f"{x:g}"

    def fill(v):
        return (v.replace("{a}", f"{num(r['a_cm'])} cm").replace("{b}", f"{num(r['b_cm'])} cm")
                .replace("{c}", f"{num(r['c_cm'])} cm").replace("{mass}", f"{num(r['mass_g'])} g"))

    text = f'object observed "{r["object"]}" {{\n'
    for k, v in slots(mapping["object"]).items():
        text += f"  {k}: {fill(v)}\n"
    text += "}\n\ntask t {\n"
    for k, v in slots(mapping["task"]).items():
        text += f"  {k}: {fill(v)}\n"
    return text + f"}}\n\nhand {mapping['hand']}\n"


def mycin(cfs):
    """MYCIN's combination of certainty factors (docs/KNOWLEDGE.md)."""
    pos = neg = 0.0
    for cf in cfs:
        if cf > 0:
            pos = pos + cf - pos * cf
        else:
            neg = neg + cf + neg * cf
    return (pos + neg) / (1 - min(abs(pos), abs(neg)))


def merged_feix_ranking(out):
    """An estimate of the Feix ranking before the engine ranks in Feix: the Cutkosky grasps'
    beliefs as Feix 1-16, and each Feix-only grasp's belief from the `suggest feix.X` evidence
    that fired on it (no ancestor evidence)."""
    ranked = [
        (NAME[g["number"]], g["belief"])
        for g in out.get("ranked", [])
        if not g.get("excluded") and g.get("eligible", True) and g.get("number") in NAME
    ]
    feix = collections.defaultdict(list)
    for fr in out.get("trace", {}).get("firings", []):
        for e in fr.get("effects", []):
            node = e.get("node", "")
            if e.get("kind") == "suggested" and node.startswith("feix."):
                feix[node[5:]].append(e["cf"])
    spelled = {k.replace(" ", "_").replace("-", "_"): k for k in FEIX}
    spelled.update({"adduction_grip": "adduction", "lateral": "lateral pinch"})
    for node, cfs in feix.items():
        name = spelled.get(node)
        if name and FEIX[name] > 16:
            ranked.append((name, mycin(cfs)))
    ranked.sort(key=lambda x: (-x[1], FEIX[x[0]]))
    return [n for n, _ in ranked]


def ranking_names(out, taxonomy):
    names = []
    for g in out.get("ranked", []):
        if g.get("excluded") or not g.get("eligible", True):
            continue
        num = g.get("number")
        if taxonomy == "cutkosky":
            # Cutkosky 1-16 are Feix 1-16; Cutkosky 15 survives as Feix 15 (fixed hook).
            names.append(NAME.get(num))
        else:
            names.append(NAME.get(num))
    return [n for n in names if n]


def cmd_rules(args):
    rows = load(args.table, args.min_observations)
    mapping = None
    if args.map != "builtin":
        with open(args.map) as f:
            mapping = json.load(f)
    binary = args.bin or os.path.join(ROOT, "target", "release", "prehensile")
    ranking = []
    firings = collections.Counter()
    with tempfile.TemporaryDirectory() as tmp:
        for i, r in enumerate(rows):
            path = os.path.join(tmp, f"row{i}.grasp")
            with open(path, "w") as f:
                f.write(problem(r, mapping))
            cmd = [binary, "choose", path, "--format", "json", "--kb", args.kb or ROOT]
            if args.taxonomy != "cutkosky":
                cmd += ["--taxonomy", args.taxonomy]
            run = subprocess.run(cmd, capture_output=True, text=True)
            if run.returncode not in (0, 1) or not run.stdout.strip():
                sys.exit(f"row {i} ({r['object']}, {r['task_group']}): {run.stderr.strip()}")
            out = json.loads(run.stdout)
            if args.merge_feix:
                ranking.append(merged_feix_ranking(out))
            else:
                ranking.append(ranking_names(out, args.taxonomy))
            for fr in out.get("trace", {}).get("firings", []):
                firings[fr.get("rule")] += 1
    label = "rules (Feix estimate)" if args.merge_feix else f"rules ({args.taxonomy})"
    show(label, figures(rows, ranking))
    if args.rows:
        for r, rank in zip(rows, ranking):
            first = rank[0] if rank else "-"
            mark = "ok" if r["dist"].get(first, 0) else "--"
            print(f"  {mark} {r['object'][:24]:24} {r['task_group'][:12]:12} n {r['n']:4}  "
                  f"first {first:22} ({r['dist'].get(first, 0):3})  top3 "
                  f"{'+' if r['majority'] in rank[:3] else ' '} majority {r['majority']}"
                  f" ({r['dist'][r['majority']]})  | {', '.join(rank[1:3])}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--table", default=TABLE)
    ap.add_argument("--min-observations", type=int, default=5)
    ap.add_argument("--folds", type=int, default=5)
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("tree")
    rp = sub.add_parser("rules")
    rp.add_argument("--bin")
    rp.add_argument("--kb")
    rp.add_argument("--taxonomy", default="cutkosky", choices=["cutkosky", "feix"])
    rp.add_argument("--rows", action="store_true")
    rp.add_argument(
        "--merge-feix",
        action="store_true",
        help="estimate the Feix ranking: Cutkosky beliefs as Feix 1-16 plus the feix.X evidence",
    )
    rp.add_argument(
        "--map",
        default=os.path.join(ROOT, "tests", "data", "human", "yale_calibration.map.json"),
        help="the column mapping evaluate reads, or `builtin` for this script's own",
    )
    args = ap.parse_args()
    {"tree": cmd_tree, "rules": cmd_rules}[args.cmd](args)


if __name__ == "__main__":
    main()
