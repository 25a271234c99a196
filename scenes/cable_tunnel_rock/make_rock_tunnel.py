#!/usr/bin/env python3
"""An uneven rocky tunnel as a triangle soup of the kind a scan or a game asset gives: open at both
ends, with holes in its walls and roof, rock flakes that stand on the wall's edges (edges shared
by three triangles: non-manifold), a bumpy floor and jittered vertices. Deterministic for a seed.
Writes meshes/rock_tunnel.obj (metres, z up, the tunnel along +x, its floor near z = 0).

usage: make_rock_tunnel.py [--length 4] [--radius 0.6] [--seed 7] [--along 100] [--around 40]
"""
import argparse
import math
import os
import random


def noise(rng_table, x, y):
    """Smooth value noise on a periodic lattice in y (around) and open in x (along)."""
    xi, yi = math.floor(x), math.floor(y)
    fx, fy = x - xi, y - yi
    sx, sy = fx * fx * (3 - 2 * fx), fy * fy * (3 - 2 * fy)
    n = len(rng_table)

    def v(i, j):
        return rng_table[(i * 7919 + j * 104729) % n]
    a = v(xi, yi) + (v(xi + 1, yi) - v(xi, yi)) * sx
    b = v(xi, yi + 1) + (v(xi + 1, yi + 1) - v(xi, yi + 1)) * sx
    return a + (b - a) * sy


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--length", type=float, default=4.0)
    p.add_argument("--radius", type=float, default=0.6)
    p.add_argument("--seed", type=int, default=7)
    p.add_argument("--along", type=int, default=100, help="rings along the tunnel")
    p.add_argument("--around", type=int, default=40, help="vertices around each ring")
    p.add_argument("--holes", type=int, default=12, help="quads removed from the walls and roof")
    p.add_argument("--flakes", type=int, default=16, help="rock flakes on wall edges (non-manifold)")
    p.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "meshes", "rock_tunnel.obj"))
    o = p.parse_args()
    rng = random.Random(o.seed)
    table = [rng.uniform(-1, 1) for _ in range(4096)]
    R, L, na, nr = o.radius, o.length, o.around, o.along
    floor = -0.55 * R  # the floor's height relative to the axis: a flattened bottom
    verts, tris = [], []
    for i in range(nr + 1):
        x = L * i / nr
        for j in range(na):
            phi = 2 * math.pi * j / na  # 0 at +y, pi/2 at +z (roof), 3pi/2 the floor
            r = R * (1 + 0.18 * noise(table, x / 0.35, j * 6.0 / na) + 0.06 * noise(table, x / 0.08 + 50, j * 24.0 / na))
            y, z = r * math.cos(phi), r * math.sin(phi)
            if z < floor:  # the floor: flattened, with bumps of a few centimetres
                z = floor + 0.025 * noise(table, x / 0.2 + 100, y / 0.2) + 0.008 * noise(table, x / 0.05 + 200, y / 0.05)
            jitter = 0.003
            verts.append((x + rng.uniform(-jitter, jitter) * (0 < i < nr), y + rng.uniform(-jitter, jitter),
                          z - floor + rng.uniform(-jitter, jitter)))
    def vid(i, j):
        return i * na + (j % na)
    # Quads facing the inside of the tunnel (the cable's side): normals toward the axis.
    quads = [(i, j) for i in range(nr) for j in range(na)]
    floor_rows = {j for j in range(na) if math.sin(2 * math.pi * j / na) < -0.45}
    holes = set()
    while len(holes) < o.holes:
        i, j = rng.randrange(2, nr - 2), rng.randrange(na)
        if j not in floor_rows and (j + 1) % na not in floor_rows:
            holes.add((i, j))
    for (i, j) in quads:
        if (i, j) in holes:
            continue
        a, b, c, d = vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1)
        tris.append((a, d, c))
        tris.append((a, c, b))
    # Flakes: a thin triangle standing on an existing wall edge, pointing into the tunnel a few
    # centimetres (its edge is then shared by three triangles).
    placed = 0
    while placed < o.flakes:
        i, j = rng.randrange(2, nr - 2), rng.randrange(na)
        if j in floor_rows or (i, j) in holes:
            continue
        a, b = vid(i, j), vid(i + 1, j)
        pa, pb = verts[a], verts[b]
        mid = [(pa[k] + pb[k]) / 2 for k in range(3)]
        toward = [0 - 0, -mid[1], (R * 0.55 - mid[2])]
        n = math.sqrt(sum(t * t for t in toward)) or 1
        tip = [mid[k] + 0.04 * toward[k] / n for k in range(3)]
        verts.append(tuple(tip))
        tris.append((a, b, len(verts) - 1))
        placed += 1
    os.makedirs(os.path.dirname(o.out), exist_ok=True)
    with open(o.out, "w") as f:
        f.write(f"# rock tunnel: {L} m long, radius {R} m, seed {o.seed}; {len(verts)} vertices, {len(tris)} triangles,\n")
        f.write(f"# open ends, {len(holes)} holes, {o.flakes} non-manifold flakes (make_rock_tunnel.py)\n")
        for v in verts:
            f.write(f"v {v[0]:.6f} {v[1]:.6f} {v[2]:.6f}\n")
        for t in tris:
            f.write(f"f {t[0] + 1} {t[1] + 1} {t[2] + 1}\n")
    print(f"{o.out}: {len(verts)} vertices, {len(tris)} triangles, {len(holes)} holes, {o.flakes} flakes")


if __name__ == "__main__":
    main()
