#!/usr/bin/env bash
# Seed corpora for the fuzz targets, from the repository's scenes, resources and test data and
# from the shared data folder beside the repository when it is there:
#   make_corpus.sh SOURCE_DIR OUT_DIR [SHARED_DATA_DIR]
# OUT_DIR/<target>/ gets one file per seed. Study seeds are rewritten so that their relative
# paths lead from tests/data/bad_studies (where fuzz_study places its input).
set -euo pipefail
src=$(cd "$1" && pwd) out=$2 shared=${3:-$src/../shared/data}
mkdir -p "$out"/{fuzz_study,fuzz_trajectory,fuzz_metrics,fuzz_urdf,fuzz_sdf,fuzz_moveit,fuzz_procedural,fuzz_mesh}
n=0
seed() {  # seed TARGET FILE
  n=$((n + 1))
  cp "$2" "$out/$1/seed_$n"
}
# Studies: scenes (paths rewritten), test studies, the bad-input suite.
for f in "$src"/scenes/*/study.json; do
  scene=$(basename "$(dirname "$f")")
  n=$((n + 1))
  python3 - "$f" "$scene" > "$out/fuzz_study/seed_$n" <<'PY'
import json, re, sys
text = open(sys.argv[1]).read()
def fix(m):
    p = m.group(2)
    if p.startswith('/') or p.startswith('..'):
        p = '../../../scenes/%s/%s' % (sys.argv[2], p) if not p.startswith('/') else p
    else:
        p = '../../../scenes/%s/%s' % (sys.argv[2], p)
    return m.group(1) + '"' + p + '"'
print(re.sub(r'("(?:mesh|file|urdf|srdf|scene|world)"\s*:\s*)"([^"]+)"', fix, text))
PY
done
for f in "$src"/tests/data/bad_studies/*.json; do seed fuzz_study "$f"; done
# Trajectories and metrics: small ones written for the purpose.
cat > "$out/fuzz_trajectory/seed_plain" <<'J'
{"format": "protoplan-trajectory", "version": 1, "study": "plain peg", "seed": 0, "time_step": 0.002,
 "bodies": ["hole_block", "peg"], "pose_layout": ["px", "py", "pz", "qw", "qx", "qy", "qz"], "guides": [[[0, 0, 0.012], [0, 0, 0.03]]],
 "states": [{"step": 0, "time": 0.0, "residual": 0.0, "poses": [[0, 0, 0, 1, 0, 0, 0], [0, 0, 0, 1, 0, 0, 0]]},
            {"step": 1, "time": 0.002, "residual": 0.0, "poses": [[0, 0, 0, 1, 0, 0, 0], [0, 0, 0.001, 1, 0, 0, 0]], "contacts": [[0, 0, 0]]},
            {"step": 2, "time": 0.004, "residual": 0.0, "poses": [[0, 0, 0, 1, 0, 0, 0], [0, 0, 0.03, 0.7071067811865476, 0.7071067811865476, 0, 0]]}]}
J
cat > "$out/fuzz_metrics/seed_plain" <<'J'
{"status": "reached_goal", "reason": "every robot reached its goal", "study": "peg", "steps": 10, "sim_time_s": 0.02, "wall_time_s": 0.1,
 "step_ms": {"median": 1, "p95": 2, "max": 3}, "phase_ms": {"forces": 0.1, "dynamics": 0.2}, "startup_ms": {"total": 30},
 "robots": [{"name": "peg", "reached": true, "final_distance_to_goal_m": 0.0001, "path_length_m": 0.06}],
 "verification": {"valid": true, "complete": true, "states": 11, "motions": 10, "exemptions": []},
 "outputs": {"keyframes": [], "video": "video.mp4"}, "provenance": {"seed": 1, "components": [{"kind": "collision", "name": "fcl"}]}}
J
printf '%s\0%s' "$(cat "$out/fuzz_metrics/seed_plain")" '{"series": {"time": [0, 1], "distance_to_goal": [1, 0]}, "units": {}}' > "$out/fuzz_metrics/seed_series"
# Descriptions and meshes.
for f in "$src"/resources/robots/*/urdf/*.urdf "$src"/tests/data/urdf/*.urdf "$src"/tests/data/bad_inputs/*.urdf; do seed fuzz_urdf "$f"; done
for f in $(find "$src/resources/worlds" "$src/tests/data/sdf" -name '*.world' -o -name '*.sdf' 2>/dev/null | sort); do seed fuzz_sdf "$f"; done
for f in "$src"/tests/data/moveit/*.yaml "$src"/tests/data/bad_inputs/*.yaml; do seed fuzz_moveit "$f"; done
for f in $(find "$src/scenes" "$src/tests/data" -name '*.shape.json' | sort); do seed fuzz_procedural "$f"; done
# Meshes: the first byte picks the format (0: STL, 1: OBJ); small files only.
for f in $(find "$src/tests/data/stl_robustness" "$src/tests/data/bad_inputs" -iname '*.stl' -size -64k | sort); do
  n=$((n + 1)); { printf '\0'; cat "$f"; } > "$out/fuzz_mesh/seed_$n"
done
for f in $(find "$src/scenes" "$src/tests/data" -iname '*.obj' -size -64k | sort); do
  n=$((n + 1)); { printf '\1'; cat "$f"; } > "$out/fuzz_mesh/seed_$n"
done
if [ -d "$shared" ]; then
  for f in $(find "$shared" -iname '*.urdf' -size -256k | sort); do seed fuzz_urdf "$f"; done
  for f in $(find "$shared" \( -iname '*.world' -o -iname '*.sdf' \) -size -256k | sort); do seed fuzz_sdf "$f"; done
  for f in $(find "$shared" -iname '*.yaml' -size -256k | sort); do seed fuzz_moveit "$f"; done
  for f in $(find "$shared" -iname '*.stl' -size -64k | sort); do n=$((n + 1)); { printf '\0'; cat "$f"; } > "$out/fuzz_mesh/seed_$n"; done
fi
for d in "$out"/*/; do echo "$(basename "$d"): $(ls "$d" | wc -l) seeds"; done
