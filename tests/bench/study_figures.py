#!/usr/bin/env python3
"""Runs a study N times and prints the medians of its metrics: start-up (plugin discovery,
study load, prepare, and the whole process for --max-steps 0), per-step time and the phase
breakdown, and the share of the whole run's wall time spent making pictures (rendering and
encoding the frames and video the study asks for). Used for docs/benchmarks.md.

usage: study_figures.py PROTOPLAN STUDY [N]
"""
import json
import statistics
import subprocess
import sys
import tempfile
import time

exe, study = sys.argv[1], sys.argv[2]
n = int(sys.argv[3]) if len(sys.argv) > 3 else 5
runs, process_ms, run_ms = [], [], []
with tempfile.TemporaryDirectory() as tmp:
    for i in range(n):
        t0 = time.perf_counter()
        subprocess.run([exe, "run", study, "--out", f"{tmp}/zero{i}", "--quiet", "--max-steps", "0"],
                       check=False, capture_output=True)
        process_ms.append((time.perf_counter() - t0) * 1e3)
        t0 = time.perf_counter()
        subprocess.run([exe, "run", study, "--out", f"{tmp}/run{i}", "--quiet"], check=True)
        run_ms.append((time.perf_counter() - t0) * 1e3)
        runs.append(json.load(open(f"{tmp}/run{i}/metrics.json")))


def med(f):
    return statistics.median(f(m) for m in runs)


m0 = runs[0]
print(f"study: {m0['study']} ({m0['polygons']} polygons, {m0['bodies']} bodies, {m0['constraints']} constraints), {n} runs, medians")
print(f"status {m0['status']}, steps {m0['steps']}, simulated {m0['sim_time_s']:.3f} s")
print(f"wall time of the planning loop: {med(lambda m: m['wall_time_s']):.3f} s")
print(f"mean step: {1e3 * med(lambda m: m['wall_time_s']) / m0['steps']:.4f} ms; "
      f"median step {med(lambda m: m['step_ms']['median']):.4f} ms, p95 {med(lambda m: m['step_ms']['p95']):.4f} ms, "
      f"max {med(lambda m: m['step_ms']['max']):.3f} ms")
total = sum(med(lambda m, k=k: m['phase_ms'][k]) for k in m0['phase_ms'])
for k in m0['phase_ms']:
    v = med(lambda m, k=k: m['phase_ms'][k])
    print(f"  phase {k:12s} {v:9.4f} ms/step  {100 * v / total:5.1f} %")
planner = sum(med(lambda m, k=k: m['phase_ms'][k]) for k in ('forces', 'dynamics', 'constraints', 'collision'))
raw = med(lambda m: m['phase_ms']['collision'])
if raw > 0:
    print(f"planner step (forces + dynamics + constraints + collision) / raw collision and distance queries: "
          f"{planner:.4f} / {raw:.4f} ms = {planner / raw:.2f}x")
for k in m0['startup_ms']:
    print(f"startup {k:10s} {med(lambda m, k=k: m['startup_ms'][k]):7.2f} ms")
print(f"whole process with --max-steps 0: {statistics.median(process_ms):.1f} ms")
print(f"whole run (exec to exit, every output): {statistics.median(run_ms):.0f} ms")
if 'outputs' in m0:
    o = m0['outputs']
    pics = [m['outputs'].get('setup_ms', 0) + m['outputs']['render_ms'] + m['outputs']['encode_ms'] for m in runs]
    share = statistics.median(100 * p / w for p, w in zip(pics, run_ms))
    print(f"pictures: {o['images_rendered']} images ({len(o['frames'])} frames, {o.get('video_frames', 0)} video frames, "
          f"{o.get('codec', 'no video')}); render {med(lambda m: m['outputs']['render_ms']):.0f} ms "
          f"({med(lambda m: m['outputs']['render_ms']) / o['images_rendered']:.1f} ms/image), "
          f"encode {med(lambda m: m['outputs']['encode_ms']):.0f} ms, setup (module, context) "
          f"{med(lambda m: m['outputs'].get('setup_ms', 0)):.0f} ms; share of the whole run: {share:.1f} %")
