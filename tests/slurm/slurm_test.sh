#!/usr/bin/env bash
# A real Slurm run (issue: use hoverguard from other projects, item 4): a one-node cluster from
# Debian's slurmctld, slurmd and munge, configured in a scratch directory (no cgroups:
# proctrack/linuxproc, task/none), examples/slurm/batch_array.sbatch submitted as 4 array
# tasks, the shards merged with `hoverguard merge`, and the merged summary compared with a
# single-machine batch of the same runs and seed: equal except `timing`. If a daemon cannot
# start, the test fails with its log (it is not skipped).
# Usage: slurm_test.sh HOVERGUARD_BINARY SOURCE_DIR   (exit 0 pass, 1 fail with the reason)
set -euo pipefail
hoverguard=$(realpath "$1")
source=$(realpath "$2")
scratch=$(mktemp -d)
fail() {
  echo "slurm_test: FAIL: $*" >&2
  for log in munged.log slurmctld.log slurmd.log; do
    [ -f "$scratch/$log" ] && { echo "--- $log (last 30 lines)" >&2; tail -30 "$scratch/$log" >&2; }
  done
  exit 1
}
cleanup() {
  for pid_file in slurmd.pid slurmctld.pid munged.pid; do
    [ -f "$scratch/$pid_file" ] && kill "$(cat "$scratch/$pid_file")" 2>/dev/null || true
  done
  sleep 1
  rm -rf "$scratch"
}
trap cleanup EXIT
for tool in munged slurmctld slurmd sbatch squeue; do
  command -v "$tool" >/dev/null || fail "$tool is not installed (setup.sh installs slurmctld, slurmd, slurm-client, munge)"
done
[ "$(id -u)" -eq 0 ] || fail "the one-node cluster runs its daemons as root (SlurmUser=root): run as root"

host=$(hostname -s)
# Ports from the process id, away from the defaults (another Slurm may run on this machine).
port=$((20000 + ($$ % 20000)))
mkdir -p "$scratch/state" "$scratch/spool" "$scratch/results"
dd if=/dev/urandom of="$scratch/munge.key" bs=1024 count=1 status=none
chmod 400 "$scratch/munge.key"
munged --force --key-file="$scratch/munge.key" --socket="$scratch/munge.socket" \
  --pid-file="$scratch/munged.pid" --log-file="$scratch/munged.log" \
  --seed-file="$scratch/munge.seed" || fail "munged did not start"

cat >"$scratch/slurm.conf" <<CONF
ClusterName=hoverguard-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$scratch/munge.socket
CredType=cred/munge
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/slurmctld.pid
SlurmdPidFile=$scratch/slurmd.pid
SlurmctldLogFile=$scratch/slurmctld.log
SlurmdLogFile=$scratch/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$scratch/slurm.conf"
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 60); do
  state=$(sinfo -h -N -o '%T' 2>/dev/null | head -1 || true)
  [ "$state" = "idle" ] && break
  sleep 1
done
[ "$state" = "idle" ] || fail "the node is '$state', not idle, after 60 s"

mission="$source/worlds/missions/wall.yaml"
runs=8
seed=11
echo "== sbatch --array=1-4 ($runs runs of $mission)"
cd "$scratch"
MISSION="$mission" RUNS=$runs SEED=$seed OUT="$scratch/results" HOVERGUARD="$hoverguard" \
  sbatch --wait --array=1-4 --cpus-per-task=1 --output="$scratch/task_%a.log" \
  "$source/examples/slurm/batch_array.sbatch" || {
    cat "$scratch"/task_*.log >&2 || true
    fail "the job array did not complete"
  }
"$hoverguard" merge "$scratch"/results/shard_* --out "$scratch/merged" || fail "hoverguard merge"
"$hoverguard" batch "$mission" --runs $runs --seed $seed --jobs 2 --out "$scratch/single" \
  >/dev/null || fail "the single-machine batch"
python3 - "$scratch/merged/summary.json" "$scratch/single/summary.json" $runs <<'PY' || fail "the merged summary differs from the single-machine one"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in ("timing", "out_dir", "shard", "shards", "jobs")}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
sa, sb = strip(a), strip(b)
if sa != sb:
    for k in sorted(set(sa) | set(sb)):
        if sa.get(k) != sb.get(k):
            print("differs:", k, sa.get(k), "vs", sb.get(k), file=sys.stderr)
    sys.exit(1)
if a.get("runs_expected") != int(sys.argv[3]) or a.get("complete") is not True:
    print("the merged batch is not complete:", a.get("runs_expected"), a.get("complete"), file=sys.stderr)
    sys.exit(1)
print("merged == single-machine (except timing):", len(sa), "fields,", a["runs_expected"], "runs")
PY
echo "slurm_test: pass"
