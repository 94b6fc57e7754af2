#!/usr/bin/env bash
# A Monte Carlo run as a Slurm job array: one shard per array task, merged by a dependent job.
#
#   sbatch --array=0-15 scripts/montecarlo-slurm.sh 1000 1 /shared/mc-run
#   (then, once all tasks are done:)
#   sbatch --dependency=afterok:<array job id> --wrap \
#     "build/harness/surgauto montecarlo-merge /shared/mc-run/shard-* --out /shared/mc-run/merged"
#
# Arguments: EPISODES SEED OUT_DIR. Every task runs `surgauto montecarlo --shard i/n` with
# i = SLURM_ARRAY_TASK_ID and n = SLURM_ARRAY_TASK_COUNT on the cores Slurm gave it; a task that
# is killed (preempted, timed out) and requeued resumes where it stopped (--resume), and the
# merged report is the same, byte for byte, as one run of all episodes on one machine.
#SBATCH --job-name=surgauto-mc
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --requeue
set -euo pipefail
episodes=${1:?episodes}
seed=${2:?seed}
out=${3:?output directory}
i=${SLURM_ARRAY_TASK_ID:?run under sbatch --array}
n=${SLURM_ARRAY_TASK_COUNT:?run under sbatch --array}
exe=${SURGAUTO:-build/harness/surgauto}
dir="$out/shard-$i"
resume=()
[ -f "$dir/run.json" ] && resume=(--resume)
exec "$exe" montecarlo --episodes "$episodes" --seed "$seed" --shard "$i/$n" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --out "$dir" --quiet "${resume[@]}"
