#!/bin/bash
# edgebench prep as a Slurm job array: each task prepares one contiguous part of the input.
# Submit:  sbatch --array=0-15 deploy/slurm/prep.sbatch /data/objaverse.jsonl /scratch/shards 16
# Then:    edgebench merge /scratch/shards/part-{0..15} --out /scratch/shards/all
# The part count is an argument, not SLURM_ARRAY_TASK_COUNT: re-submitting one task
# (sbatch --array=2 deploy/slurm/prep.sbatch IN OUT 16) then redoes part 2 of 16 only, and
# --resume keeps its finished shards, with byte-identical results. Arrays start at 0. A task
# requeued while the old one still runs is refused by the part folder's lock (exit 1).
#SBATCH --job-name=edgebench-prep
#SBATCH --cpus-per-task=8
#SBATCH --mem=8G
#SBATCH --time=04:00:00
#SBATCH --output=prep-%A_%a.log
set -euo pipefail
USAGE="usage: sbatch --array=0-(PARTS-1) prep.sbatch INPUT OUT_ROOT PARTS [CONFIG]"
INPUT=${1:?$USAGE}
OUT_ROOT=${2:?$USAGE}
PARTS=${3:?$USAGE}
CONFIG=${4:-}
exec edgebench prep --input "$INPUT" --out "$OUT_ROOT/part-$SLURM_ARRAY_TASK_ID" \
  --shard-index "$SLURM_ARRAY_TASK_ID" --num-shards "$PARTS" \
  --threads "$SLURM_CPUS_PER_TASK" --resume ${CONFIG:+--config "$CONFIG"}
