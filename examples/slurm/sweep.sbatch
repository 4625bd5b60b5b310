#!/bin/bash
# A study on a Slurm cluster: a job array runs the shards, a dependent job
# merges them. Submit from the repository root, after creating the folder
# of the jobs' output files (Slurm opens them before the script runs and
# does not create folders):
#
#   mkdir -p results/slurm
#   jobid=$(sbatch --parsable examples/slurm/sweep.sbatch)
#   sbatch --dependency=afterok:$jobid examples/slurm/merge.sbatch
#
# The array has one task per case of the default config (friction_sweep,
# 6 cases), each on one core: size --array (and --cpus-per-task, which
# becomes --threads) to the study, e.g. sbatch --array=0-3
# --cpus-per-task=2 for two cases per task of an 8-case study.
#
# Each array task is one shard: `walkopt run` reads SLURM_ARRAY_TASK_ID and
# SLURM_ARRAY_TASK_COUNT (and SLURM_ARRAY_TASK_MIN/STEP) itself, so the
# command needs no --shard. Shards are disjoint and together cover every
# case; each writes its own folder, which `walkopt merge` combines into
# exactly the folder a single run would have written.
#SBATCH --job-name=walkopt-sweep
#SBATCH --array=0-5
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=results/slurm/%x-%A_%a.out

set -euo pipefail
CONFIG=${CONFIG:-configs/friction_sweep.yaml}
STUDY=$(basename "$CONFIG" .yaml)
OUT=results/slurm/$STUDY/shard-$SLURM_ARRAY_TASK_ID

# --resume: a requeued or restarted task keeps the cases it had finished.
# Exit code 1 (some case did not converge) is a result, not a failure of
# the job: its reason is in the case's solution.json.
status=0
build/bin/walkopt run "$CONFIG" --out "$OUT" --threads "$SLURM_CPUS_PER_TASK" \
  --resume || status=$?
if [ "$status" -gt 1 ]; then exit "$status"; fi

