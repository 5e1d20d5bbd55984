#!/bin/bash
# edgebench render as a Slurm job array: each task renders one contiguous part of the input.
# Submit:  sbatch --array=0-15 deploy/slurm/render.sbatch /data/objaverse.txt /scratch/views 16
# Then:    edgebench render --merge /scratch/views/part-{0..15} --out /scratch/views/all
# (the merge equals one run byte for byte: images, tars, index.json, failures.jsonl). The part
# count is an argument, not SLURM_ARRAY_TASK_COUNT: re-submitting one task redoes that part
# only, and --resume keeps its finished objects. Arrays start at 0. G-Objaverse's layout, one
# tar per object, as its loaders read it (docs/RENDER.md, "Layouts").
#SBATCH --job-name=edgebench-render
#SBATCH --cpus-per-task=8
#SBATCH --mem=8G
#SBATCH --time=12:00:00
#SBATCH --output=render-%A_%a.log
set -euo pipefail
USAGE="usage: sbatch --array=0-(PARTS-1) render.sbatch INPUT OUT_ROOT PARTS"
INPUT=${1:?$USAGE}
OUT_ROOT=${2:?$USAGE}
PARTS=${3:?$USAGE}
exec edgebench render --input "$INPUT" --out "$OUT_ROOT/part-$SLURM_ARRAY_TASK_ID" \
  --shard-index "$SLURM_ARRAY_TASK_ID" --num-shards "$PARTS" \
  --layout gobjaverse --tar --threads "$SLURM_CPUS_PER_TASK" --resume --quiet
