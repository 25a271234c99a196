#!/usr/bin/env bash
# The Slurm backend against a real single-node Slurm (slurm_cluster.sh): a 4-variant sweep
# whose task 3 is killed (a Slurm job that dies) ends with 3 results kept and a message naming
# the dead task; a rerun submits that one variant alone and completes the sweep; collect then
# summarises all four. Skipped (exit 77) only when the daemons cannot start, with the reason.
#
# usage: slurm_sweep.sh PROTOPLAN SOURCE_DIR
set -u
exe=$1; src=$2
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/protoplan_slurm.XXXXXX")
cluster="$tmp/cluster"; out="$tmp/sweep"
sweep="$src/tests/data/sweeps/sweep_four.json"
export PROTOPLAN_CACHE_DIR="$tmp/cache"

finish() { bash "$here/slurm_cluster.sh" down "$cluster"; rm -rf "$tmp"; }
trap finish EXIT
fail() {
  echo "FAILED: $*"
  for f in "$out"/slurm/*.out "$cluster"/log/*.log; do [ -f "$f" ] && { echo "--- $f"; tail -n 20 "$f"; }; done
  exit 1
}

bash "$here/slurm_cluster.sh" up "$cluster"
rc=$?
if [ $rc -eq 77 ]; then echo "SKIPPED: single-node Slurm could not start (reason above)"; exit 77; fi
[ $rc -eq 0 ] || fail "slurm_cluster.sh up exited $rc"
export SLURM_CONF="$cluster/slurm.conf"

# 1. Task 3 kills itself before its run: the sweep says which task died and how; the other
#    three variants keep their results; exit 3 (a variant without a result).
"$exe" sweep "$sweep" --out "$out" --backend slurm --jobs 2 --retries 0 --poll 0.5 \
  --setup 'if [ "$SLURM_ARRAY_TASK_ID" = 3 ]; then kill -9 $$; fi' >"$tmp/first.out" 2>"$tmp/first.err"
rc=$?
cat "$tmp/first.err"
[ $rc -eq 3 ] || fail "first sweep exited $rc, expected 3"
grep -q '^#SBATCH --array=0-3%2$' "$out/slurm/array_1.sh" || fail "array_1.sh lacks '#SBATCH --array=0-3%2'"
grep -Eq 'v0003: Slurm task [0-9]+_3 ended FAILED \(exit code 0:9\) without finishing its run' "$tmp/first.err" \
  || fail "no message naming the dead task 3"
ok=$(grep -c ',reached_goal,' "$out/summary.csv")
[ "$ok" = 3 ] || fail "first sweep: $ok variants reached the goal, expected 3"
grep -q '^v0003,.*,no_result,' "$out/summary.csv" || fail "v0003 is not listed without a result"

# 2. The rerun submits the dead variant alone and completes the sweep.
"$exe" sweep "$sweep" --out "$out" --backend slurm --poll 0.5 >"$tmp/second.out" 2>"$tmp/second.err"
rc=$?
cat "$tmp/second.err" "$tmp/second.out"
[ $rc -eq 0 ] || fail "second sweep exited $rc, expected 0"
grep -Eq 'submitted job [0-9]+ \(1 tasks' "$tmp/second.err" || fail "the rerun did not submit exactly the one missing variant"
[ "$(python3 -c 'import json,sys; print(len(json.load(open(sys.argv[1]))))' "$out/v0003/attempts.json")" = 2 ] \
  || fail "v0003/attempts.json does not record both attempts"

# 3. collect: four rows, all reached and verified; the comparison page.
"$exe" collect "$out" || fail "collect failed"
[ "$(grep -c ',reached_goal,every robot reached its goal,.*,true,true,' "$out/summary.csv")" = 4 ] \
  || fail "summary.csv does not list four verified successes: $(cat "$out/summary.csv")"
grep -q 'id="variants"' "$out/sweep.html" || fail "sweep.html has no variant table"
python3 - "$out" <<'PY' || fail "sessions.json lacks the Slurm sessions"
import json, sys
s = json.load(open(sys.argv[1] + "/sessions.json"))
assert [x["backend"] for x in s] == ["slurm", "slurm"], s
assert s[1]["attempts"] == 1 and s[1]["skipped"] == 3, s
PY
echo "slurm sweep: the dead task reported, the other results kept, the rerun completed it"
