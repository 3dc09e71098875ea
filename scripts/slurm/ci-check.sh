#!/usr/bin/env bash
# CI: a study run as a 3-task Slurm array on a real single-node Slurm, gathered, and compared
# with the same study run locally (results.csv equal but for wall-clock columns).
#   scripts/slurm/ci-check.sh QUADLAB_BINARY
set -euo pipefail
cd "$(dirname "$0")/../.."
bin="$(realpath "$1")"
work="$(mktemp -d)"
trap 'bash scripts/slurm/local-cluster.sh stop; rm -rf "$work"' EXIT
eval "$(bash scripts/slurm/local-cluster.sh start)"
study="$PWD/scripts/slurm/ci-study.toml"
( cd "$work" && QUADLAB="$bin" sbatch --wait --array=1-3 --chdir="$work" \
    "$OLDPWD/scripts/slurm/study.sbatch" "$study" "$work/slurm" >/dev/null )
cat "$work"/slurm-*.out | grep -E '^shard ' | sort
"$bin" study "$study" --out "$work/slurm" --gather
"$bin" study "$study" --out "$work/local" >/dev/null
python3 - "$work/slurm/results.csv" "$work/local/results.csv" <<'PY'
import csv, sys
wall = {"wall_time_s", "mpc_solve_ms_mean"}
a, b = (list(csv.DictReader(open(p))) for p in sys.argv[1:])
strip = lambda rows: [{k: v for k, v in r.items() if k not in wall} for r in rows]
assert len(a) == len(b) == 12, (len(a), len(b))
assert strip(a) == strip(b), "sharded and local results differ"
print(f"slurm: {len(a)} cases from a 3-task array equal the local run (wall-clock columns aside)")
PY
