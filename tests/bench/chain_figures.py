#!/usr/bin/env python3
"""The seed's Fig. 3 and Fig. 5 for the chain scenes (SPEC §3), on this machine.

Fig. 3: planning time and time per step against the number of active joints (adaptive dynamics
in count mode, k active joints, re-selected every R steps), with full DCA as the baseline.
Fig. 5: the largest joint-angle difference from the full-dynamics run over time, for several
thresholds epsilon (threshold mode).

usage: chain_figures.py PROTOPLAN OUTDIR [--quick] [--scene NAME]
Fig. 3 for chain_serial_walls (300 joints), chain_tunnel (600) and chain_catheter (2,500; 5, 10 and
15 % active), Fig. 5 on the serial walls. Writes OUTDIR/fig3.md, OUTDIR/fig5.md and
OUTDIR/fig3_<scene>.svg; prints the tables. --scene NAME: Fig. 3 of that scene only
(OUTDIR/fig3_NAME.md).

usage: chain_figures.py PROTOPLAN OUTDIR --metrics
How the adaptive metrics are computed (the articulated dynamics' `metrics` and
`metric_refresh`): full DCA, then count mode (25 % active on the serial walls, 10 % in the tunnel) re-selected every 1 and 10 steps with
the full-pass metrics and the force-based ones (changed, rigid refresh), for both scenes (or
--scene NAME); writes OUTDIR/metrics.md.
"""
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def study(scene, dynamics, record_every=None):
    path = os.path.join(ROOT, "scenes", scene, "study.json")
    s = json.load(open(path))
    for o in s["scene"]["obstacles"]:
        if isinstance(o["mesh"], dict):  # {"file": ..., "scale": ...}
            o["mesh"]["file"] = os.path.join(ROOT, "scenes", scene, o["mesh"]["file"])
        else:
            o["mesh"] = os.path.join(ROOT, "scenes", scene, o["mesh"])
    s["components"]["dynamics"].update(dynamics)
    s["outputs"] = {"clearance_every": 0}
    if record_every:
        s["simulation"]["record_every"] = record_every
    return s


def run(exe, s, tmp, tag):
    f = os.path.join(tmp, tag + ".json")
    out = os.path.join(tmp, tag)
    json.dump(s, open(f, "w"))
    subprocess.run([exe, "run", f, "--out", out], capture_output=True)
    m = json.load(open(os.path.join(out, "metrics.json")))
    return m, out


def fig3(exe, tmp, scene, n, fractions, everies):
    rows = []
    m, _ = run(exe, study(scene, {"adaptive": "off"}), tmp, scene + "_full")
    full = m["wall_time_s"]
    rows.append(("full DCA", n, 1, m))
    for R in everies:
        for f in fractions:
            k = max(1, round(n * f))
            m, _ = run(exe, study(scene, {"adaptive": "count", "active_joints": k, "reprioritize_every": R}), tmp,
                       "%s_k%d_R%d" % (scene, k, R))
            rows.append(("count", k, R, m))
    lines = ["| scene | dynamics | active joints | re-selected every | status | steps | planning time (s) | "
             "mean step (ms) | dynamics (ms/step) | speed-up vs full |", "|" + "---|" * 10]
    for kind, k, R, m in rows:
        lines.append("| %s | %s | %d | %s | %s | %d | %.2f | %.3f | %.3f | %.2fx |" % (
            scene, kind, k, "-" if kind == "full DCA" else "%d steps" % R, m["status"], m["steps"], m["wall_time_s"],
            1e3 * m["wall_time_s"] / max(1, m["steps"]), m["phase_ms"]["dynamics"], full / m["wall_time_s"]))
    return lines, rows, full


def svg(rows, full, title):
    pts = {}
    for kind, k, R, m in rows:
        if kind == "full DCA":
            continue
        pts.setdefault(R, []).append((k, 1e3 * m["wall_time_s"] / max(1, m["steps"]), m["status"] == "reached_goal"))
    base = [1e3 * m["wall_time_s"] / max(1, m["steps"]) for kind, k, R, m in rows if kind == "full DCA"][0]
    kmax = max(k for kind, k, R, m in rows)
    ymax = max([base] + [y for v in pts.values() for _, y, _ in v]) * 1.15
    W, H, L, B = 560, 340, 60, 40
    X = lambda k: L + (W - L - 20) * k / kmax
    Y = lambda y: H - B - (H - B - 30) * y / ymax
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" font-size="11">' % (W, H),
           '<text x="%d" y="16" font-size="13">%s</text>' % (L, title),
           '<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="black"/>' % (L, H - B, W - 20, H - B),
           '<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="black"/>' % (L, H - B, L, 30),
           '<text x="%d" y="%d">active joints</text>' % (W // 2, H - 8),
           '<text x="8" y="%d" transform="rotate(-90 12 %d)">time per step (ms)</text>' % (H // 2, H // 2),
           '<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="#888" stroke-dasharray="5,4"/>' % (L, Y(base), W - 20, Y(base)),
           '<text x="%d" y="%.1f" fill="#666">full DCA %.2f ms</text>' % (W - 160, Y(base) - 4, base)]
    colors = ["#d62728", "#1f77b4", "#2ca02c"]
    for i, (R, v) in enumerate(sorted(pts.items())):
        v.sort()
        out.append('<polyline fill="none" stroke="%s" points="%s"/>' % (colors[i % 3], " ".join("%.1f,%.1f" % (X(k), Y(y)) for k, y, _ in v)))
        for k, y, ok in v:
            out.append('<circle cx="%.1f" cy="%.1f" r="3" fill="%s"/>' % (X(k), Y(y), colors[i % 3] if ok else "white") +
                       ('' if ok else '<circle cx="%.1f" cy="%.1f" r="3" fill="none" stroke="%s"/>' % (X(k), Y(y), colors[i % 3])))
        out.append('<text x="%d" y="%d" fill="%s">re-selected every %d step%s</text>' % (L + 10, 40 + 14 * i, colors[i % 3], R, "" if R == 1 else "s"))
    for t in range(0, 6):
        k = kmax * t / 5
        out.append('<text x="%.1f" y="%d" text-anchor="middle">%d</text>' % (X(k), H - B + 14, k))
        y = ymax * t / 5
        out.append('<text x="%d" y="%.1f" text-anchor="end">%.2f</text>' % (L - 4, Y(y) + 4, y))
    out.append("</svg>")
    return "\n".join(out)


def joints(out):
    t = json.load(open(os.path.join(out, "trajectory.json")))
    return [(s["time"], s["joints"]) for s in t["states"]]


def fig5(exe, tmp, scene, epsilons, times):
    _, out = run(exe, study(scene, {"adaptive": "off"}, record_every=10), tmp, scene + "_f5_full")
    ref = joints(out)
    lines = ["| scene | epsilon ((rad/s^2)^2) | status | steps | " + " | ".join("max deviation at %g s (rad)" % t for t in times) + " |",
             "|" + "---|" * (4 + len(times))]
    for eps in epsilons:
        m, out = run(exe, study(scene, {"adaptive": "threshold", "epsilon": eps}, record_every=10), tmp, "%s_f5_%g" % (scene, eps))
        mine = joints(out)
        pairs = list(zip(ref, mine))  # same time step and recording: state i is at the same time
        cells = []
        for t in times:
            if not pairs or pairs[-1][0][0] < t - 1e-9:
                cells.append("-")  # one of the runs ended earlier
                continue
            cells.append("%.3g" % max(max(abs(x - y) for x, y in zip(a, b)) for (ta, a), (_, b) in pairs if ta <= t + 1e-9))
        lines.append("| %s | %g | %s | %d | %s |" % (scene, eps, m["status"], m["steps"], " | ".join(cells)))
    return lines


def metrics_table(exe, tmp, only=None):
    lines = ["| scene | dynamics | active joints | re-selected every | metrics | status | steps | planning time (s) | "
             "mean step (ms) | dynamics (ms/step) | speed-up vs full |", "|" + "---|" * 11]
    # 25 % active on the serial walls (fewer get stuck at the last wall there), 10 % in the tunnel
    for scene, n, share in [("chain_serial_walls", 300, 0.25), ("chain_tunnel", 600, 0.10)]:
        if only and scene != only:
            continue
        m, _ = run(exe, study(scene, {"adaptive": "off"}), tmp, scene + "_full")
        full = m["wall_time_s"]
        rows = [("full DCA", n, "-", "-", m)]
        k = round(share * n)
        for R in [1, 10]:
            for metrics, refresh in [("full_pass", "changed"), ("forces", "changed"), ("forces", "rigid")]:
                dyn = {"adaptive": "count", "active_joints": k, "reprioritize_every": R, "metrics": metrics, "metric_refresh": refresh}
                m, _ = run(exe, study(scene, dyn), tmp, "%s_%s_%s_R%d" % (scene, metrics, refresh, R))
                rows.append(("count", k, "%d steps" % R, metrics if metrics == "full_pass" else "forces, " + refresh, m))
        for kind, k, R, metrics, m in rows:
            lines.append("| %s | %s | %d | %s | %s | %s | %d | %.2f | %.3f | %.3f | %.2fx |" % (
                scene, kind, k, R, metrics, m["status"], m["steps"], m["wall_time_s"], 1e3 * m["wall_time_s"] / max(1, m["steps"]),
                m["phase_ms"]["dynamics"], full / m["wall_time_s"]))
    return lines


def main():
    exe, outdir = sys.argv[1], sys.argv[2]
    quick = "--quick" in sys.argv
    os.makedirs(outdir, exist_ok=True)
    if "--metrics" in sys.argv:
        with tempfile.TemporaryDirectory() as tmp:
            only = sys.argv[sys.argv.index("--scene") + 1] if "--scene" in sys.argv else None
            lines = metrics_table(exe, tmp, only)
        open(os.path.join(outdir, "metrics.md"), "w").write("\n".join(lines) + "\n")
        print("\n".join(lines))
        return
    only = sys.argv[sys.argv.index("--scene") + 1] if "--scene" in sys.argv else None
    wide = [0.15] if quick else [0.05, 0.10, 0.15, 0.25, 0.5]
    scenes = [("chain_serial_walls", 300, wide), ("chain_tunnel", 600, wide),
              ("chain_catheter", 2500, [0.10] if quick else [0.05, 0.10, 0.15])]  # the 2,500 joints at 10-15 %
    with tempfile.TemporaryDirectory() as tmp:
        all3 = []
        for scene, n, fractions in scenes:
            if only and scene != only:
                continue
            lines, rows, full = fig3(exe, tmp, scene, n, fractions, [10] if quick else [1, 10])
            all3 += lines if not all3 else lines[2:]
            open(os.path.join(outdir, "fig3_%s.svg" % scene), "w").write(svg(rows, full, "%s (%d joints)" % (scene, n)))
        open(os.path.join(outdir, "fig3_%s.md" % only if only else "fig3.md"), "w").write("\n".join(all3) + "\n")
        print("\n".join(all3))
        if only:
            return
        f5 = fig5(exe, tmp, "chain_serial_walls", [1.0] if quick else [0.1, 1.0, 10.0, 100.0], [0.5, 1, 2, 4, 8])
        open(os.path.join(outdir, "fig5.md"), "w").write("\n".join(f5) + "\n")
        print("\n".join(f5))

if __name__ == "__main__":
    main()
