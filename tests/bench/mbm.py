#!/usr/bin/env python3
"""MotionBenchMaker UR5 benchmark: our pipeline vs OMPL RRTConnect alone, problem by problem.

For every problem of the three families of shared/data/mbm_ur5 (bookshelf_small, box,
table_pick: 100 each), one study is generated (tools/moveit_studies.py: the original UR5 +
Robotiq description, the scene through `moveit_scene`, the request through `moveit_request`),
then in one pass:

  ours       `protoplan run STUDY` — OMPL RRTConnect in joint space (sampler "ompl"), the path
             followed in reduced coordinates (`joint_path_following`, dynamics `articulated`) and
             the trajectory verified; success = metrics.json status "reached_goal" (reached AND
             verified: a path that does not verify is "invalid_path"); time = planning +
             simulation + verification (metrics.json), the study's loading excluded;
  OMPL alone `mbm_ompl STUDY` — the same planner on the same validity checker (sampler_ompl's),
             no simplification, no simulation; success = an exact solution in the budget;
             time = the plan.

Path length (rad, joint space) and the smallest clearance (m, distance queries every 0.02 rad)
are measured by mbm_ompl for both: the planner's path, and our recorded trajectory.

    tests/bench/mbm.py [--build build/release] [--data ../shared/data/mbm_ur5] [--out /tmp/mbm]
                       [--families box_ur5,...] [--limit N] [--time-limit 10] [--timeout 300]
                       [--urdf R.urdf --srdf R.srdf] [--clearance-step 0.02]

Writes OUT/results.json (one record per problem) and prints the per-family table that
docs/benchmarks.md shows.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
FAMILIES = ["bookshelf_small_ur5", "box_ur5", "table_pick_ur5"]


def run(cmd, timeout):
    t0 = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        return p.returncode, p.stdout, p.stderr, time.monotonic() - t0
    except subprocess.TimeoutExpired:
        return None, "", "timeout", time.monotonic() - t0


def ours(protoplan, study, out, timeout):
    rc, _, err, wall = run([protoplan, "run", study, "--out", out], timeout)
    rec = {"wall": wall, "rc": rc}
    try:
        with open(os.path.join(out, "metrics.json")) as f:
            m = json.load(f)
    except (OSError, ValueError):
        rec.update(status="no_metrics", reason=err.strip()[-300:])
        return rec
    plan = m.get("plans", [{}])[0] if m.get("plans") else {}
    verification = m.get("verification") or {}
    rec.update(status=m.get("status"), reason=m.get("reason", ""), steps=m.get("steps"),
               plan_seconds=plan.get("seconds"), plan_figures=plan.get("figures", {}),
               run_seconds=m.get("wall_time_s"), step_ms=m.get("step_ms", {}).get("median"),
               verify_seconds=verification.get("check_s"), verified=verification.get("valid"), metrics=m)
    return rec


def median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def fmt(x, spec):
    return "-" if x is None else format(x, spec)


def table(results):
    lines = ["| family | problems | ours: reached & verified | OMPL RRTConnect: solved | median time ours (s) | median time RRTConnect (s) | ours ÷ RRTConnect (median of ratios) | path length ours / OMPL (rad, median) | min clearance ours / OMPL (m, median) |",
             "|---|---|---|---|---|---|---|---|---|"]
    groups = {f: [r for r in results if r["family"] == f] for f in FAMILIES}
    groups["all"] = results
    for name, rs in groups.items():
        if not rs:
            continue
        ok = [r for r in rs if r["ours"].get("status") == "reached_goal"]
        solved = [r for r in rs if r["ompl"].get("found")]
        t_ours = median([r["ours"]["time"] for r in ok])
        t_ompl = median([r["ompl"].get("seconds") for r in solved])
        both = [r for r in ok if r["ompl"].get("found") and r["ompl"].get("seconds")]
        ratio = median([r["ours"]["time"] / r["ompl"]["seconds"] for r in both])
        lo = median([r["ours"].get("path_length") for r in ok]), median([r["ompl"].get("path_length") for r in solved])
        cl = median([r["ours"].get("clearance") for r in ok]), median([r["ompl"].get("clearance") for r in solved])
        lines.append("| %s | %d | %d (%.1f %%) | %d (%.1f %%) | %s | %s | %s | %s / %s | %s / %s |" % (
            name, len(rs), len(ok), 100.0 * len(ok) / len(rs), len(solved), 100.0 * len(solved) / len(rs),
            fmt(t_ours, ".3f"), fmt(t_ompl, ".3f"), fmt(ratio, ".2f"), fmt(lo[0], ".2f"), fmt(lo[1], ".2f"),
            fmt(cl[0], ".4f"), fmt(cl[1], ".4f")))
    return "\n".join(lines)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    p.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data", "mbm_ur5"))
    p.add_argument("--out", default="/tmp/protoplan_mbm")
    p.add_argument("--families", default=",".join(FAMILIES))
    p.add_argument("--limit", type=int, default=0, help="problems per family (0: all)")
    p.add_argument("--time-limit", type=float, default=10.0, help="planning budget, s (both sides)")
    p.add_argument("--timeout", type=float, default=300.0, help="wall limit of one run, s")
    p.add_argument("--urdf", help="the robot description (default DATA/ur5.urdf, the fine meshes; "
                                  "resources/robots/ur5_robotiq/ur5_robotiq85.urdf is the coarse-gripper copy)")
    p.add_argument("--srdf", help="its SRDF (default DATA/ur5.srdf)")
    p.add_argument("--clearance-step", type=float, default=0.02,
                   help="largest joint change (rad) between the states the clearance is measured at")
    args = p.parse_args()
    protoplan = os.path.join(args.build, "bin", "protoplan")
    mbm_ompl = os.path.join(args.build, "bin", "mbm_ompl")
    data = os.path.abspath(args.data)
    results = []
    for family in args.families.split(","):
        studies = os.path.join(args.out, "studies", family)
        gen = [sys.executable, os.path.join(ROOT, "tools", "moveit_studies.py"), os.path.join(data, "problems", family), studies,
               "--urdf", args.urdf or os.path.join(data, "ur5.urdf"), "--srdf", args.srdf or os.path.join(data, "ur5.srdf"),
               "--search-root", data,
               "--time-limit", str(args.time_limit), "--prefix", family + "_"]
        names = subprocess.run(gen, check=True, capture_output=True, text=True).stdout.split()
        if args.limit:
            names = names[: args.limit]
        for study in names:
            name = os.path.splitext(os.path.basename(study))[0]
            out = os.path.join(args.out, "runs", name)
            r = {"family": family, "problem": name, "ours": ours(protoplan, study, out, args.timeout)}
            m = r["ours"].pop("metrics", None)
            if m is not None and r["ours"].get("plan_seconds") is not None:
                # Time to a verified trajectory: the plan (before the first step) and the run from
                # its first step to its verified end (wall_time_s: simulation, and verification,
                # which runs beside it and is waited for); loading and writing files excluded.
                r["ours"]["time"] = r["ours"]["plan_seconds"] + (m.get("wall_time_s") or 0)
            traj = os.path.join(out, "trajectory.json")
            cmd = [mbm_ompl, study, "--step", str(args.clearance_step)] + (["--trajectory", traj] if os.path.exists(traj) else [])
            rc, so, err, _ = run(cmd, args.timeout)
            try:
                alone = json.loads(so)
            except ValueError:
                alone = {"ompl": {"found": False, "message": err.strip()[-300:]}}
            r["ompl"] = alone.get("ompl", {})
            for k, v in alone.get("trajectory", {}).items():
                r["ours"][k] = v
            results.append(r)
            print("%-28s ours %-14s %7s s   ompl %-5s %7s s" % (name, r["ours"].get("status"), fmt(r["ours"].get("time"), ".3f"),
                                                              r["ompl"].get("found"), fmt(r["ompl"].get("seconds"), ".3f")),
                  flush=True)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    print()
    print(table(results))


if __name__ == "__main__":
    main()
