#!/usr/bin/env bash
# A single-node Slurm on loopback, run as the current user in a folder of its own: munged with
# its own key and socket, slurmctld and slurmd with a generated slurm.conf (no accounting, no
# cgroups). For the Slurm sweep test and for measuring the Slurm backend by hand.
#
#   slurm_cluster.sh up DIR     start it; prints the line to source: export SLURM_CONF=DIR/slurm.conf
#   slurm_cluster.sh down DIR   stop it (the daemons this script started in DIR)
#
# `up` exits 77 with the reason when the daemons cannot start (not installed, refused).
set -u
cmd=${1:-}; dir=${2:-}
[ -n "$cmd" ] && [ -n "$dir" ] || { echo "usage: $0 up|down DIR" >&2; exit 2; }
dir=$(mkdir -p "$dir" && cd "$dir" && pwd)
export SLURM_CONF="$dir/slurm.conf"

log_tail() {
  for f in "$dir"/log/*.log "$dir"/munge/munged.log; do
    [ -f "$f" ] && { echo "--- $f"; tail -n 15 "$f"; }
  done
}

down() {
  if [ -f "$dir/slurm.conf" ]; then scontrol shutdown >/dev/null 2>&1; fi
  for p in slurmd slurmctld; do
    if [ -f "$dir/$p.pid" ]; then
      pid=$(cat "$dir/$p.pid")
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill "$pid" 2>/dev/null
      rm -f "$dir/$p.pid"
    fi
  done
  if [ -f "$dir/munge/munged.pid" ]; then
    munged -s --socket="$dir/munge/munge.socket" >/dev/null 2>&1 || kill "$(cat "$dir/munge/munged.pid")" 2>/dev/null
    rm -f "$dir/munge/munged.pid"
  fi
}

cannot() { echo "slurm_cluster: the daemons cannot start: $*" >&2; log_tail >&2; down; exit 77; }

if [ "$cmd" = down ]; then down; exit 0; fi
[ "$cmd" = up ] || { echo "usage: $0 up|down DIR" >&2; exit 2; }

for tool in munged slurmctld slurmd sbatch squeue scontrol sinfo python3; do
  command -v "$tool" >/dev/null || cannot "$tool is not installed (Debian: slurm-wlm and munge, in .ci/packages.txt)"
done
mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
chmod 711 "$dir/munge"
head -c 1024 /dev/urandom > "$dir/munge/munge.key" && chmod 600 "$dir/munge/munge.key"
munged -f --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" --pid-file="$dir/munge/munged.pid" \
  --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" 2>"$dir/log/munged.err" \
  || cannot "munged failed: $(cat "$dir/log/munged.err")"

read -r ctld_port slurmd_port < <(python3 -c '
import socket
ports = []
for _ in range(2):
    s = socket.socket(); s.bind(("127.0.0.1", 0)); ports.append(s.getsockname()[1]); s.close()
print(*ports)')
host=$(hostname -s)
user=$(id -un)
cat > "$SLURM_CONF" <<EOF
ClusterName=protoplan-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=$user
SlurmdUser=$user
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -c -i 2>"$dir/log/slurmctld.err" || cannot "slurmctld failed: $(cat "$dir/log/slurmctld.err")"
slurmd -c 2>"$dir/log/slurmd.err" || cannot "slurmd failed: $(cat "$dir/log/slurmd.err")"
for _ in $(seq 60); do
  [ "$(sinfo -h -o %T 2>/dev/null)" = idle ] && { echo "export SLURM_CONF=$SLURM_CONF"; exit 0; }
  sleep 0.5
done
cannot "the node did not come up idle within 30 s (sinfo: $(sinfo -h -o '%T %E' 2>&1))"
