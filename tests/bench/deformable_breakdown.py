#!/usr/bin/env python3
"""The seed's per-step breakdown table for the deformable scenes (SPEC §4), on this machine.

Runs the deformable studies scenes/deformable_walls and scenes/catheter_vessels with the
collision backends
  overlap25d (defaults: the 2.5D tests only above cull_min_pairs candidate pairs),
  overlap25d with cull_min_pairs 0 (the 2.5D culling on every pair, as the seed does),
  fcl (BVH refit, no 2.5D tests),
each `repeats` times, and prints the median ms per step of: constraint update (the soft forces
and the volume / surface-tension / material-limit projections and the contact response), 2.5D
overlap (occlusion-query culling, with the refit of the deformed mesh), exact triangle tests, the
system solve (integration) and the whole step, from metrics.json (phase_ms and the plugins'
subphase_ms_per_step).

usage: deformable_breakdown.py PROTOPLAN [--repeats N] [--scene NAME]
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
VARIANTS = [("overlap25d", {"name": "overlap25d"}),
            ("overlap25d, culling every pair", {"name": "overlap25d", "cull_min_pairs": 0}),
            ("fcl", {"name": "fcl"})]


def study(scene, collision):
    d = os.path.join(ROOT, "scenes", scene)
    s = json.load(open(os.path.join(d, "study.json")))
    for o in s["scene"]["obstacles"] + s["scene"]["robots"]:
        m = o["mesh"]
        if isinstance(m, str):
            o["mesh"] = os.path.join(d, m)
        else:
            m["file"] = os.path.join(d, m["file"])
    s["components"]["collision"] = collision
    s["outputs"] = {"clearance_every": 0}
    return s


def breakdown(m):
    sub, ph = m.get("subphase_ms_per_step", {}), m["phase_ms"]
    # The engine's "collision" phase is the time inside the collision world (culling, refit,
    # exact tests); overlap25d splits it further. Constraint update: the soft forces and the
    # constraints' own work (projections, the per-point contact response).
    collision = ph.get("collision", 0)
    overlap = sub.get("collision overlap25d.overlap_2_5d", 0) + sub.get("collision overlap25d.refit", 0)
    exact = collision - overlap
    return {"constraints": ph.get("forces", 0) + ph.get("constraints", 0), "overlap": overlap, "exact": exact,
            "solve": ph.get("dynamics", 0), "total": m["wall_time_s"] * 1e3 / max(m["steps"], 1),
            "steps": m["steps"], "status": m["status"]}


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    exe = sys.argv[1]
    repeats = int(sys.argv[sys.argv.index("--repeats") + 1]) if "--repeats" in sys.argv else 3
    scenes = [sys.argv[sys.argv.index("--scene") + 1]] if "--scene" in sys.argv else ["deformable_walls", "catheter_vessels"]
    print("| scene | collision | steps | constraint update | 2.5D overlap | exact tests | system solve | total ms/step |")
    print("|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for scene in scenes:
            for label, coll in VARIANTS:
                rows = []
                for r in range(repeats):
                    f = os.path.join(tmp, f"{scene}.json")
                    out = os.path.join(tmp, f"{scene}_{r}")
                    json.dump(study(scene, coll), open(f, "w"))
                    subprocess.run([exe, "run", f, "--out", out, "--quiet"], capture_output=True)
                    rows.append(breakdown(json.load(open(os.path.join(out, "metrics.json")))))
                med = {k: statistics.median(x[k] for x in rows) for k in ("constraints", "overlap", "exact", "solve", "total")}
                st = rows[0]
                print(f"| {scene} | {label} | {st['steps']} ({st['status']}) | {med['constraints']:.3f} | {med['overlap']:.3f} | "
                      f"{med['exact']:.3f} | {med['solve']:.3f} | {med['total']:.3f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
