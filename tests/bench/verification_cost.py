#!/usr/bin/env python3
"""The run's own trajectory check against its planning loop, per study (docs/benchmarks.md,
issue 17): reads OUT/<study>/metrics.json of runs already made and prints a Markdown table of
loop_cpu_s, verification.check_cpu_s, their ratio, the resolution, the number of collision
checks and wait_s; with BEFORE (a folder of runs of another build) also whether each
trajectory.json is byte-identical to that build's.

usage: verification_cost.py OUT [BEFORE]
  e.g. for s in $(ls scenes); do build/release/bin/protoplan run scenes/$s/study.json --out out/$s --quiet; done
       python3 tests/bench/verification_cost.py out
"""
import hashlib
import json
import os
import sys


def md5(path):
    with open(path, "rb") as f:
        return hashlib.md5(f.read()).hexdigest()


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    out, before = sys.argv[1], sys.argv[2] if len(sys.argv) == 3 else None
    head = "| study | status | steps | loop CPU s | check CPU s | check ÷ loop | resolution | checks | wait s |"
    print(head + (" trajectory vs before |" if before else ""))
    print("|---" * (head.count("|") - 1 + (1 if before else 0)) + "|")
    for s in sorted(os.listdir(out)):
        p = os.path.join(out, s, "metrics.json")
        if not os.path.exists(p):
            continue
        m = json.load(open(p))
        v = m.get("verification", {})
        loop, check = m.get("loop_cpu_s", 0.0), v.get("check_cpu_s", 0.0)
        share = f"{check / loop * 100:.0f} %" if loop > 0 else "-"
        row = (f"| {s} | {m['status']} | {m['steps']} | {loop:.2f} | {check:.2f} | {share} | "
               f"{v.get('resolution_m', 0) * 1e3:.3g} mm | {v.get('collision_checks')} | {v.get('wait_s', 0):.2f} |")
        if before:
            old = os.path.join(before, s, "trajectory.json")
            same = "new study" if not os.path.exists(old) else (
                "identical" if md5(old) == md5(os.path.join(out, s, "trajectory.json")) else "changed")
            row += f" {same} |"
        print(row)


if __name__ == "__main__":
    main()
