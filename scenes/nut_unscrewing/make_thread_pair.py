#!/usr/bin/env python3
"""An ISO metric thread pair (ISO 68-1 basic profile, ISO 261 coarse pitches): a bolt and a nut
that fits it with a given radial play, as procedural shapes (meshes/bolt.shape.json and
meshes/nut.shape.json) that protoplan's `procedural` importer builds exactly on the profile.

usage: make_thread_pair.py [--size M12] [--pitch P_mm] [--play 0.1] [--bolt-threads 8] [--nut-threads 3]
  --size          M3 ... M24 (the nominal diameter in mm; the coarse pitch of ISO 261 unless --pitch)
  --play          radial clearance between bolt and nut, mm (each takes half)
  --bolt-threads  threaded length of the bolt, in pitches (it stands on a hexagon head below z = 0)
  --nut-threads   the nut's length, in pitches (across flats as ISO 4032: about 1.5 d)
The nut is authored at z = (bolt threads - nut threads) pitches, a whole number of pitches up the
bolt, so its thread meets the bolt's in phase: apart by the play, not touching.
"""
import argparse
import json
import math
import os

COARSE = {3: 0.5, 4: 0.7, 5: 0.8, 6: 1.0, 8: 1.25, 10: 1.5, 12: 1.75, 14: 2.0, 16: 2.0, 20: 2.5, 24: 3.0}


def main():
    a = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    a.add_argument("--size", default="M12")
    a.add_argument("--pitch", type=float, help="mm; default the coarse pitch of the size")
    a.add_argument("--play", type=float, default=0.1, help="mm")
    a.add_argument("--bolt-threads", type=int, default=8)
    a.add_argument("--nut-threads", type=int, default=3)
    a.add_argument("--segments", type=int, default=32, help="meridians per turn")
    a.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "meshes"))
    o = a.parse_args()
    d = float(o.size.lstrip("Mm"))
    P = o.pitch if o.pitch else COARSE[int(d)]
    H = math.sqrt(3) / 2 * P
    mm = 1e-3
    bolt = {"protoplan_shape": 1,
            "description": f"ISO metric bolt M{d:g} x {P:g}: {o.bolt_threads} pitches of thread (basic profile, minor diameter "
                           f"{d - 2 * 5 / 8 * H:.4g} mm) less {o.play / 2:g} mm of radius, on a hexagon head",
            "parts": [{"threaded_rod": {"diameter": d * mm, "pitch": P * mm, "length": o.bolt_threads * P * mm,
                                        "play": o.play * mm, "segments": o.segments}},
                      {"hex_prism": {"across_flats": 1.5 * d * mm, "height": 0.65 * d * mm}, "position": [0, 0, -0.325 * d * mm]}]}
    nut = {"protoplan_shape": 1,
           "description": f"ISO metric nut M{d:g} x {P:g}, {o.nut_threads} pitches long, the thread grown by {o.play / 2:g} mm of radius",
           "parts": [{"threaded_nut": {"diameter": d * mm, "pitch": P * mm, "length": o.nut_threads * P * mm, "play": o.play * mm,
                                       "outer_radius": 0.75 * d * mm, "segments": o.segments}}]}
    os.makedirs(o.out, exist_ok=True)
    for name, shape in (("bolt", bolt), ("nut", nut)):
        with open(os.path.join(o.out, name + ".shape.json"), "w") as f:
            json.dump(shape, f, indent=2)
            f.write("\n")
    print(f"M{d:g} x {P:g}: pitch diameter {d - 0.649519 * P:.4g} mm, minor {d - 1.082532 * P:.4g} mm, radial play {o.play:g} mm; "
          f"nut at z = {(o.bolt_threads - o.nut_threads) * P:g} mm, off the bolt after {o.nut_threads} turns")


if __name__ == "__main__":
    main()
