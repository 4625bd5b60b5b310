#!/bin/bash
# Merges the shard folders of examples/slurm/sweep.sbatch into one results
# folder, identical to that of a single run of the study:
#
#   mkdir -p results/slurm
#   jobid=$(sbatch --parsable examples/slurm/sweep.sbatch)
#   sbatch --dependency=afterok:$jobid examples/slurm/merge.sbatch
#SBATCH --job-name=walkopt-merge
#SBATCH --time=00:10:00
#SBATCH --output=results/slurm/%x-%j.out

set -euo pipefail
CONFIG=${CONFIG:-configs/friction_sweep.yaml}
STUDY=$(basename "$CONFIG" .yaml)
# Exit code 1 only says that some case did not converge.
build/bin/walkopt merge results/slurm/"$STUDY"/shard-* --out "results/$STUDY" \
  || [ $? -le 1 ]
