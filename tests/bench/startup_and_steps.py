#!/usr/bin/env python3
"""Start-up and per-step time of shipped studies for two (or more) builds, runs alternating
between the builds so that a loaded machine's drift hits each alike. Pictures, report, CSV and the
sampler comparison are turned off (they are not planning); the study is otherwise as shipped.
Prints, per study and build, the median over the repeats of metrics.json startup_ms.total (plugins,
study load, prepare), of the per-step median step_ms.median and of the mean step (wall_time_s /
steps: a study whose steps are bimodal, like the peg's, has a median of microseconds), and the
ratios of both to the first build.

usage: startup_and_steps.py REPEATS STUDIES PROTOPLAN [PROTOPLAN ...]
  STUDIES  comma-separated names under scenes/ (peg_removal,chain_tunnel,car_painting)
Example (docs/benchmarks.md, the redesign): startup_and_steps.py 5 peg_removal,chain_tunnel,car_painting old/bin/protoplan build/release/bin/protoplan
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    repeats, studies, exes = int(sys.argv[1]), sys.argv[2].split(","), sys.argv[3:]
    print(f"{'study':20} {'build':40} {'start-up ms':>12} {'step ms (median)':>17} {'ratio':>7} {'step ms (mean)':>15} {'ratio':>7}")
    for name in studies:
        study = json.load(open(os.path.join(root, "scenes", name, "study.json")))
        outputs = study.get("outputs", {})
        study["outputs"] = {k: v for k, v in outputs.items() if k in ("clearance_every", "route", "coverage")}
        study["outputs"]["trajectory_csv"] = False
        path = os.path.join(root, "scenes", name, f".bench_{os.getpid()}.json")
        json.dump(study, open(path, "w"))
        figures = {e: ([], [], []) for e in exes}
        try:
            for _ in range(repeats):
                for e in exes:
                    with tempfile.TemporaryDirectory() as out:
                        subprocess.run([e, "run", path, "--out", out, "--quiet"], check=False, capture_output=True)
                        m = json.load(open(os.path.join(out, "metrics.json")))
                        figures[e][0].append(m["startup_ms"]["total"])
                        figures[e][1].append(m["step_ms"]["median"])
                        figures[e][2].append(1e3 * m["wall_time_s"] / max(1, m["steps"]))
        finally:
            os.remove(path)
        base = statistics.median(figures[exes[0]][1])
        baseMean = statistics.median(figures[exes[0]][2])
        for e in exes:
            s, t, u = (statistics.median(figures[e][k]) for k in range(3))
            print(f"{name:20} {e[-40:]:40} {s:12.1f} {t:17.4f} {t / base:7.3f} {u:15.4f} {u / baseMean:7.3f}")


if __name__ == "__main__":
    main()
