#!/usr/bin/env python3
"""Planning CPU of shipped studies for two builds, comparable on a loaded machine: each run's
process CPU time (user + sys, from the kernel) minus the CPU of the run's own trajectory check
(metrics.json verification.check_cpu_s, 0 for a build without it), with pictures, report, CSV
and the sampler comparison off. Runs alternate between the builds; prints medians and the ratio
to the first build, and each build's median start-up (metrics.json startup_ms.total).

usage: planning_cpu.py REPEATS STUDIES PROTOPLAN [PROTOPLAN ...]
  e.g. planning_cpu.py 3 peg_removal,chain_tunnel,car_painting old/bin/protoplan build/release/bin/protoplan
"""
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    repeats, studies, exes = int(sys.argv[1]), sys.argv[2].split(","), sys.argv[3:]
    print(f"{'study':20} {'build':44} {'planning CPU s':>15} {'ratio':>7} {'start-up ms':>12}")
    for name in studies:
        study = json.load(open(os.path.join(root, "scenes", name, "study.json")))
        outputs = study.get("outputs", {})  # as startup_and_steps.py: no pictures, report or CSV
        study["outputs"] = {k: v for k, v in outputs.items() if k in ("clearance_every", "route", "coverage")}
        study["outputs"]["trajectory_csv"] = False
        path = os.path.join(root, "scenes", name, f".bench_cpu_{os.getpid()}.json")
        json.dump(study, open(path, "w"))
        cpu = {e: [] for e in exes}
        start = {e: [] for e in exes}
        try:
            for _ in range(repeats):
                for e in exes:
                    with tempfile.TemporaryDirectory() as out:
                        before = child_cpu()
                        subprocess.run([e, "run", path, "--out", out, "--quiet"], check=True, stdout=subprocess.DEVNULL)
                        spent = child_cpu() - before
                        m = json.load(open(os.path.join(out, "metrics.json")))
                        cpu[e].append(spent - m.get("verification", {}).get("check_cpu_s", 0.0))
                        start[e].append(m["startup_ms"]["total"])
        finally:
            os.remove(path)
        ref = statistics.median(cpu[exes[0]])
        for e in exes:
            c = statistics.median(cpu[e])
            print(f"{name:20} {e[-44:]:44} {c:15.3f} {c / ref:7.3f} {statistics.median(start[e]):12.1f}")

if __name__ == "__main__":
    main()
