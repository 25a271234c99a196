#!/usr/bin/env python3
"""Studies from MoveIt motion-planning problems: one study per problem of a folder.

A problem is a planning scene `sceneNNNN.yaml` (the obstacles, read by the `moveit_scene`
importer) and a motion-plan request `requestNNNN.yaml` (start state and goal joint constraints,
read by the arm's `moveit_request` key), as MotionBenchMaker writes them. Each study plans the
arm with the `ompl` sampler in joint space and follows the path with `joint_path_following` on
the arm in reduced coordinates (`articulated` dynamics), so its run is a simulated, verified
trajectory (docs/study_format.md, "MoveIt problems").

    tools/moveit_studies.py PROBLEMS OUT --urdf ROBOT.urdf [--srdf ROBOT.srdf] [--search-root DIR]
                            [--end-effector tool0] [--planner RRTConnect] [--time-limit 10] [--seed 1]

writes OUT/<problem>.json (paths relative to OUT) and prints their names. Problems without both
files are skipped with a note on stderr.
"""
import argparse
import json
import os
import re
import sys


def study(name, scene, request, args, out):
    rel = lambda p: os.path.relpath(os.path.abspath(p), os.path.abspath(out))
    urdf = {"file": rel(args.urdf)}
    if args.search_root:
        urdf["search_roots"] = [rel(r) for r in args.search_root]
    if args.srdf:
        urdf["srdf"] = rel(args.srdf)
    sampler = {"name": "ompl", "planner": args.planner, "time_limit": args.time_limit}
    return {
        "protoplan": 1,
        "name": name,
        "description": "MoveIt problem " + os.path.basename(request) + " in " + os.path.basename(scene) +
                       ": planned by OMPL " + args.planner + " in joint space, followed in reduced coordinates and verified.",
        "seed": args.seed,
        "scene": {
            "obstacles": [{"name": "scene", "mesh": rel(scene), "color": [0.62, 0.55, 0.45]}],
            "robots": [{"name": "arm", "coordinates": "reduced", "urdf": urdf, "moveit_request": rel(request), "end_effector": args.end_effector}],
        },
        "constraints": [{"type": "joint_path_following", "robot": "arm", "speed": args.speed}],
        "components": {"dynamics": "articulated", "collision": "fcl", "solver": "gauss_seidel", "sampler": sampler},
        "simulation": {"time_step": args.time_step, "max_steps": args.max_steps, "record_every": args.record_every},
        "outputs": {"clearance_every": args.clearance_every, "report": args.report, "trajectory_csv": False},
    }


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("problems", help="folder of sceneNNNN.yaml / requestNNNN.yaml")
    p.add_argument("out", help="folder the studies are written to")
    p.add_argument("--urdf", required=True)
    p.add_argument("--srdf")
    p.add_argument("--search-root", action="append", default=[], help="where package:// URIs are looked for (repeatable)")
    p.add_argument("--end-effector", default="tool0")
    p.add_argument("--planner", default="RRTConnect")
    p.add_argument("--time-limit", type=float, default=10.0, help="planning budget, s")
    p.add_argument("--speed", type=float, default=1.0, help="joint speed along the path, rad/s")
    p.add_argument("--time-step", type=float, default=0.004)
    p.add_argument("--max-steps", type=int, default=20000)
    p.add_argument("--record-every", type=int, default=1)
    p.add_argument("--clearance-every", type=int, default=0, help="steps between clearance measurements (0: none)")
    p.add_argument("--report", action="store_true", help="write report.html too")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--prefix", default="", help="prefix of the study names and files")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    found = 0
    for f in sorted(os.listdir(args.problems)):
        m = re.fullmatch(r"request(\d+)\.ya?ml", f)
        if not m:
            continue
        scene = os.path.join(args.problems, "scene" + m.group(1) + ".yaml")
        if not os.path.exists(scene):
            print("moveit_studies: " + f + " has no scene" + m.group(1) + ".yaml; skipped", file=sys.stderr)
            continue
        name = args.prefix + m.group(1)
        path = os.path.join(args.out, name + ".json")
        with open(path, "w") as o:
            json.dump(study(name, scene, os.path.join(args.problems, f), args, args.out), o, indent=2)
            o.write("\n")
        print(path)
        found += 1
    if found == 0:
        print("moveit_studies: no requestNNNN.yaml with its sceneNNNN.yaml in " + args.problems, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
