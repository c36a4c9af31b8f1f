#!/bin/bash
# One task of a boomdyn sweep's Slurm job array: runs line $SLURM_ARRAY_TASK_ID
# of OUT/variants.txt (skipped when that variant's summary.json exists and
# does not say "interrupted").
# Submitted by `scripts/sweep CASE key=... --slurm`, as
#   sbatch --array=1-N%JOBS scripts/sweep.sbatch OUT /path/to/scripts/sweep [--plot]
# Collect the results afterwards with `scripts/sweep --collect OUT` (the sweep
# also submits a job that does it once the array has finished).
#SBATCH --job-name=boomdyn-sweep
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -eu
[ $# -ge 2 ] || { echo "usage: sbatch --array=1-N sweep.sbatch OUT SWEEP [--plot]" >&2; exit 2; }
[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || { echo "sweep.sbatch: not a job array task (no SLURM_ARRAY_TASK_ID)" >&2; exit 2; }
exec "$2" --run-one "$1" "$SLURM_ARRAY_TASK_ID" "${3:-}"
