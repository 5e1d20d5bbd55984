#!/bin/bash
# edgebench prep as a Slurm job array: each task prepares one contiguous part of the input.
# Submit:  sbatch --array=0-15 deploy/slurm/prep.sbatch /data/objaverse.jsonl /scratch/shards
# Then:    edgebench merge /scratch/shards/part-{0..15} --out /scratch/shards/all
# A task that was killed (preempted, time limit) is simply resubmitted: --resume keeps its
# finished shards and redoes the rest, with byte-identical results.
#SBATCH --job-name=edgebench-prep
#SBATCH --cpus-per-task=8
#SBATCH --mem=8G
#SBATCH --time=04:00:00
#SBATCH --output=prep-%A_%a.log
set -euo pipefail
INPUT=${1:?usage: sbatch --array=0-N prep.sbatch INPUT OUT_ROOT [CONFIG]}
OUT_ROOT=${2:?}
CONFIG=${3:-}
# The part index and count come from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT.
exec edgebench prep --input "$INPUT" --out "$OUT_ROOT/part-$SLURM_ARRAY_TASK_ID" \
  --threads "$SLURM_CPUS_PER_TASK" --resume ${CONFIG:+--config "$CONFIG"}
