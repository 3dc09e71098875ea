#!/usr/bin/env bash
# Runs every shipped scenario with the given quadlab binary and writes, per scenario, the
# summary without its wall-clock fields and the SHA-256 of the recording into OUT_DIR, so two
# builds can be compared (`diff -r A B`): same summaries and byte-identical recordings mean
# unchanged behaviour.
#   scripts/behaviour-snapshot.sh BINARY OUT_DIR
set -euo pipefail
bin="$1"; out="$2"
cd "$(dirname "$0")/.."
mkdir -p "$out"
cases=()
for s in scenarios/*.toml; do cases+=("$(basename "$s" .toml)|"); done
# The other controller, the other plant and the latency wrapper.
cases+=("trot|controller.kind=rql" "trot|plant.kind=rigid_body" "push|mismatch.latency_ticks=5")
cases+=("trot|estimator.kind=\"kf\"" "trot_randomized|estimator.kind=\"kf\"")
for c in "${cases[@]}"; do
  scenario="${c%%|*}"; set_arg="${c#*|}"
  name="$scenario${set_arg:+_${set_arg//[^a-z0-9]/-}}"
  tmp="$(mktemp -d)"
  "$bin" run "scenarios/$scenario.toml" --out "$tmp" ${set_arg:+--set "$set_arg"} >/dev/null
  python3 - "$tmp/summary.json" > "$out/$name.summary.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for k in ["wall_time_s", "real_time_factor", "mpc_solve_ms_mean", "mpc_solve_ms_p99", "mpc_solve_ms_max", "quadlab_version", "versions"]:
    d.pop(k, None)
d.get("scenario", {}).pop("source", None)
print(json.dumps(d, indent=1, sort_keys=True))
PY
  sha256sum < "$tmp/recording.rrd" | cut -d' ' -f1 > "$out/$name.rrd.sha256"
  rm -rf "$tmp"
  echo "$name: $(head -c 16 "$out/$name.rrd.sha256")"
done
