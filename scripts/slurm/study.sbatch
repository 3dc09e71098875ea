#!/usr/bin/env bash
# One shard of a quadlab study per Slurm array task:
#   sbatch --array=1-K scripts/slurm/study.sbatch STUDY.toml OUT_DIR
# Task i runs shard i of K (quadlab reads SLURM_ARRAY_TASK_ID/MIN/COUNT itself). The binary
# is $QUADLAB if set, else the release build of the checkout the job was submitted from.
# A re-queued or retried task skips the cases already finished (each case's summary.json is
# written to a temporary name and renamed, so a half-written case never counts).
#SBATCH --job-name=quadlab-study
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
study="${1:?usage: sbatch --array=1-K study.sbatch STUDY.toml OUT_DIR}"
out="${2:?usage: sbatch --array=1-K study.sbatch STUDY.toml OUT_DIR}"
bin="${QUADLAB:-${SLURM_SUBMIT_DIR:-.}/target/release/quadlab}"
exec "$bin" study "$study" --out "$out" --jobs "${SLURM_CPUS_PER_TASK:-1}"
