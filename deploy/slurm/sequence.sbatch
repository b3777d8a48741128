#!/usr/bin/env bash
# The showcase's 240-frame shot at 1280x720 as a Slurm job array: task i of 0-7 renders shard
# i/8 (`--shard auto/8` reads SLURM_ARRAY_TASK_ID) into one shared folder, with a manifest per
# shard. Submit with `sbatch deploy/slurm/sequence.sbatch`; when every task is done,
# `glint-merge frames/showcase` checks the whole. A task that failed is rerun with
# `sbatch --array=I deploy/slurm/sequence.sbatch` and writes the same bytes.
# tests/examples/shards.rs runs this script locally with the variables Slurm would set.
#SBATCH --job-name=glint-showcase
#SBATCH --array=0-7
#SBATCH --cpus-per-task=4
#SBATCH --mem=2G
#SBATCH --time=00:30:00
#SBATCH --output=glint-showcase-%A_%a.log
set -euo pipefail

shards=8
glint=${GLINT:-target/release/examples/showcase}
frames=${FRAMES:-240}
size=${SIZE:-1280x720}
out=${OUT:-frames/showcase}
# srun under Slurm; a test runs the line directly (SRUN=env).
launch=${SRUN-srun}

$launch "$glint" --headless --frames "$frames" --size "$size" --sequence "$out" \
    --shard "auto/$shards" --out "${TMPDIR:-/tmp}/glint-last-${SLURM_ARRAY_TASK_ID}.png"
