#!/usr/bin/env bash
# A tooluse trial sweep as a Slurm job array: each array task runs one shard of the same sweep.
#
#   sbatch --array=0-15 scripts/sweep.slurm scrape "kitchen,/data/tools" "kitchen,/data/containers"
#   # when all tasks are done:
#   cat sweep-scrape/shard-*.jsonl > sweep-scrape/results.jsonl
#   tooluse report sweep-scrape/results.jsonl      # Markdown table + sweep-scrape/results.png
#
# Arguments: TASK TOOLS CONTAINERS [SEEDS]. TOOLUSE (default: tooluse on PATH) is the program.
# An episode is single-threaded and needs well under 1 GB.
#SBATCH --job-name=tooluse-sweep
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=04:00:00
#SBATCH --output=tooluse-sweep-%A_%a.log
set -euo pipefail
task="$1" tools="$2" containers="$3" seeds="${4:-1}"
: "${SLURM_ARRAY_TASK_ID:?run this with sbatch --array=0-(N-1)}"
shards="${SLURM_ARRAY_TASK_COUNT:?}"
out="sweep-$task"
mkdir -p "$out"
"${TOOLUSE:-tooluse}" trials --task "$task" --tools "$tools" --containers "$containers" --seeds "$seeds" \
  --shard "$SLURM_ARRAY_TASK_ID/$shards" --out "$out/shard-$SLURM_ARRAY_TASK_ID.jsonl"
