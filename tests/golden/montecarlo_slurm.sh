#!/usr/bin/env bash
# The Slurm job array of scripts/montecarlo-slurm.sh on a one-node cluster of its own
# (ctest -R montecarlo.slurm): slurmctld and slurmd started here with a configuration in a scratch
# folder (no systemd, no munge: auth/none, cred/none), the script submitted as a 2-task array with
# a dependent merge job, and the merged report compared, byte for byte (wall time and workers
# apart), with one process running every episode. Skips (exit 77) when Slurm is not installed or
# the daemons cannot start here (they need root for their spool and ports).
# Usage: montecarlo_slurm.sh SURGAUTO SOURCE_DIR WORK_DIR
set -euo pipefail
exe=$(realpath "$1")
src=$(realpath "$2")
work=$3
rm -rf "$work"
mkdir -p "$work"
work=$(realpath "$work")
for tool in slurmctld slurmd sbatch squeue scontrol; do
  command -v "$tool" >/dev/null 2>&1 || { echo "montecarlo_slurm: SKIP: $tool is not installed (Debian: slurmctld slurmd slurm-client)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "montecarlo_slurm: SKIP: slurmd needs root here"; exit 77; }

# The same episodes as montecarlo.tools: 2 physics episodes of seed 5.
episodes=2
seed=5
strip() { grep -v '"wall_s"\|"jobs"\|"episodes_per_minute"' "$1"; }

# A port pair nobody listens on.
port=$((20000 + ($$ % 20000)))
while ss -ltn 2>/dev/null | grep -q ":$port \|:$((port + 1)) "; do port=$((port + 2)); done
node=$(hostname -s)
mkdir -p "$work/state" "$work/spool"
cat >"$work/slurm.conf" <<EOF
ClusterName=surgauto-test
SlurmctldHost=$node
SlurmUser=root
AuthType=auth/none
CredType=cred/none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$node CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$work/slurm.conf
pids=()
stop() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap stop EXIT
trap 'exit 143' TERM INT  # a CTest timeout: the daemons are stopped too
slurmctld -D -i -f "$SLURM_CONF" >"$work/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$work/slurmd.out" 2>&1 &
pids+=($!)
# The node up and idle within 30 s, or the daemons could not run here.
up=0
for _ in $(seq 1 300); do
  if scontrol show node "$node" 2>/dev/null | grep -q "State=IDLE"; then up=1; break; fi
  sleep 0.1
done
if [ $up -ne 1 ]; then
  echo "montecarlo_slurm: SKIP: the one-node cluster did not come up; its logs:"
  tail -5 "$work/slurmctld.log" "$work/slurmd.log" "$work/slurmctld.out" "$work/slurmd.out" 2>/dev/null || true
  exit 77
fi

# The array (one shard a task), then the merge once every task ended well.
export SURGAUTO=$exe
run=$work/run
mkdir -p "$run"
# --cpus-per-task=1 over the script's 2: both tasks at once on this node's 2 CPUs.
array=$(sbatch --parsable --chdir="$src" --output="$work/task-%a.out" --cpus-per-task=1 --array=0-1 \
  "$src/scripts/montecarlo-slurm.sh" "$episodes" "$seed" "$run")
array=${array%%;*}
merge=$(sbatch --parsable --chdir="$src" --output="$work/merge.out" --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --wrap "'$exe' montecarlo-merge '$run/shard-0' '$run/shard-1' --out '$run/merged'")
merge=${merge%%;*}
# Until the merge job has ended (sbatch --wait polls at long intervals: 30 s here), at most 4 min.
state=""
for _ in $(seq 1 1200); do
  state=$(scontrol show job "$merge" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -1)
  case $state in
    COMPLETED | FAILED | CANCELLED | TIMEOUT | NODE_FAIL | OUT_OF_MEMORY | BOOT_FAIL | DEADLINE | PREEMPTED) break ;;
  esac
  sleep 0.2
done
# montecarlo-merge exits 0 when every episode succeeded, 1 when some failed: both a completed run
# (FAILED with exit code 1 is that); a cancelled merge is a task that failed.
exit_code=$(scontrol show job "$merge" 2>/dev/null | sed -n 's/.* ExitCode=\([0-9]*\):.*/\1/p' | head -1)
if { [ "$state" != COMPLETED ] && ! { [ "$state" = FAILED ] && [ "$exit_code" = 1 ]; }; } || [ ! -s "$run/merged/episodes.jsonl" ]; then
  echo "montecarlo_slurm: no merged report (the merge job: ${state:-unknown}, exit ${exit_code:-?}); the tasks' and the merge's output:" >&2
  cat "$work"/task-*.out "$work/merge.out" >&2 2>/dev/null || true
  squeue >&2 || true
  exit 1
fi

# One process, every episode.
status=0
"$exe" montecarlo --episodes "$episodes" --seed "$seed" --jobs 2 --quiet --out "$work/whole" >/dev/null || status=$?
[ $status -le 1 ] || { echo "montecarlo_slurm: the one-process run exited $status" >&2; exit 1; }
cmp "$work/whole/episodes.jsonl" "$run/merged/episodes.jsonl"
diff <(strip "$work/whole/summary.json") <(strip "$run/merged/summary.json")
n=$(wc -l <"$run/merged/episodes.jsonl")
[ "$n" -eq "$episodes" ] || { echo "montecarlo_slurm: $n episodes merged, expected $episodes" >&2; exit 1; }
echo "montecarlo slurm: a 2-task array and its dependent merge on a one-node cluster give the one-process run's bytes ($n episodes)"
