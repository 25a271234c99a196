#!/usr/bin/env python3
"""The share of a study's wall time that its pictures cost: the whole run (exec to exit, every
output the study asks for) against the same study with frames and video switched off, N runs
each, medians (and the CPU time, user + sys, of both). Used for docs/benchmarks.md.

usage: picture_share.py PROTOPLAN STUDY [N]
"""
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

exe, study = sys.argv[1], sys.argv[2]
n = int(sys.argv[3]) if len(sys.argv) > 3 else 5
doc = json.load(open(study))
doc.setdefault("outputs", {})
doc["outputs"]["frames"] = False
doc["outputs"]["video"] = False
# Beside the original, so that its relative mesh paths still resolve.
fd, bare = tempfile.mkstemp(prefix=".no_pictures_", suffix=".json", dir=os.path.dirname(os.path.abspath(study)))
with os.fdopen(fd, "w") as f:
    json.dump(doc, f)


def run(path, out):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([exe, "run", path, "--out", out, "--quiet"], check=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, json.load(open(f"{out}/metrics.json"))


try:
    with tempfile.TemporaryDirectory() as tmp:
        rows = {"with": [], "without": []}
        for i in range(n):
            rows["with"].append(run(study, f"{tmp}/with{i}"))
            rows["without"].append(run(bare, f"{tmp}/without{i}"))
        med = lambda k, i: statistics.median(r[i] for r in rows[k])
        w, wo = med("with", 0), med("without", 0)
        cw, cwo = med("with", 1), med("without", 1)
        m = rows["with"][0][2]
        o = m.get("outputs", {})
        print(f"study: {m['study']}, {n} runs each, medians")
        print(f"planning loop {statistics.median(r[2]['wall_time_s'] for r in rows['with']):.3f} s with pictures, "
              f"{statistics.median(r[2]['wall_time_s'] for r in rows['without']):.3f} s without")
        print(f"whole run: {w:.3f} s with pictures, {wo:.3f} s without: pictures' share {100 * (w - wo) / w:.1f} %")
        print(f"CPU (user + sys): {cw:.3f} s with, {cwo:.3f} s without: pictures' share {100 * (cw - cwo) / cw:.1f} %")
        print(f"pictures: {o.get('images_rendered')} images ({len(o.get('frames', []))} frames, {o.get('video_frames', 0)} video "
              f"frames, {o.get('video_frames_left_out_still', 0)} left out still); render "
              f"{statistics.median(r[2]['outputs']['render_ms'] for r in rows['with']):.0f} ms, encode "
              f"{statistics.median(r[2]['outputs']['encode_ms'] for r in rows['with']):.0f} ms, waited after planning "
              f"{statistics.median(r[2]['outputs'].get('wait_after_planning_ms', 0) for r in rows['with']):.0f} ms")
finally:
    os.remove(bare)
