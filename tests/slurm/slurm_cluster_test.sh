#!/usr/bin/env bash
# Integration test of `g2dp experiment slurm` on a real scheduler: starts a one-node Slurm cluster
# on localhost (munged, slurmctld, slurmd with a generated slurm.conf, all in a temporary folder
# and on their own ports), submits a 2-shard experiment as an sbatch array with a dependent merge
# job, waits for it, and checks that its table equals the single-machine run's. Stops the daemons
# it started. Needs Debian's slurm-wlm and munge (tools/install_deps.sh installs them) and root
# (munged and slurmd run as root here).
# Usage: slurm_cluster_test.sh G2DP_BINARY
set -euo pipefail
g2dp="$(realpath "$1")"
[ "$(id -u)" -eq 0 ] || { echo "slurm test: skipped (needs root for munged and slurmd)"; exit 77; }
for tool in munged slurmctld slurmd sbatch squeue; do
  command -v "$tool" >/dev/null || { echo "slurm test: $tool missing (run tools/install_deps.sh)"; exit 1; }
done
work="$(mktemp -d /tmp/g2dp_slurm.XXXXXX)"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  [ -f "$work/munged.pid" ] && kill "$(cat "$work/munged.pid")" 2>/dev/null || true
  sleep 1
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "slurm test: $*"; for f in "$work"/*.log "$work"/run/slurm-*.log; do [ -f "$f" ] && { echo "== $f"; tail -20 "$f"; }; done; exit 1; }

# munge, with its own key, socket and files
mkdir -p "$work/munge" && chmod 700 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
socket="$work/munge/munge.socket"
munged --force --key-file="$work/munge/munge.key" --socket="$socket" \
  --pid-file="$work/munged.pid" --log-file="$work/munged.log" --seed-file="$work/munge/seed" \
  || fail "munged did not start"

# slurm.conf for one node (this host), ports away from the defaults
host="$(hostname -s)"
mkdir -p "$work/state" "$work/spool"
cat > "$work/slurm.conf" <<CONF
ClusterName=g2dptest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=26817
SlurmdPort=26818
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
SchedulerType=sched/backfill
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -D -f "$SLURM_CONF" >"$work/slurmctld.out" 2>&1 & pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$work/slurmd.out" 2>&1 & pids+=($!)
for _ in $(seq 60); do
  sinfo -h -o %t 2>/dev/null | grep -qE "idle|mix" && break
  sleep 1
done
sinfo -h -o %t | grep -qE "idle|mix" || fail "the node did not come up: $(sinfo 2>&1 | tail -2)"

# a small suite and a 2-variant experiment
"$g2dp" scenarios generate --suite val --count 1 --threads 2 --out "$work/suite" >/dev/null
cat > "$work/e.yaml" <<YAML
name: slurm_test
suites: [$work/suite]
modes: [nr]
variants:
  - {label: IDM, planner: idm}
  - {label: CV, planner: constant_velocity}
YAML
cd "$work"
"$g2dp" experiment slurm e.yaml --shards 2 --cpus 1 --time 00:20:00 --out "$work/run" --binary "$g2dp" >/dev/null
bash "$work/run/submit.sh" >"$work/submit.out" || fail "sbatch failed: $(cat "$work/submit.out")"
for _ in $(seq 600); do
  [ -f "$work/run/merged.csv.gz" ] && [ -z "$(squeue -h 2>/dev/null)" ] && break
  sleep 1
done
[ -f "$work/run/merged.csv.gz" ] || fail "no merged rows after 600 s; queue: $(squeue 2>&1)"
ls "$work/run"/rows.shard-1-of-2.csv "$work/run"/rows.shard-2-of-2.csv >/dev/null || fail "shard rows missing"

# the same experiment on this machine alone
"$g2dp" experiment run e.yaml --threads 2 --out "$work/single" >/dev/null
"$g2dp" experiment report e.yaml --rows "$work/run/merged.csv.gz" > "$work/cluster.md"
"$g2dp" experiment report e.yaml --rows "$work/single/rows.csv" > "$work/single.md"
diff "$work/cluster.md" "$work/single.md" || fail "the cluster's table differs from the single-machine run's"
grep -q "| CV |" "$work/cluster.md" || fail "the table lacks a variant"
echo "slurm test passed: the 2-shard Slurm run's table equals the single-machine run's"
