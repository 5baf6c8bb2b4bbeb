#!/usr/bin/env bash
# Issue 4's goal on one core: 20 s of the elastic UH-60A at 1 ms, the whole
# `rotordrive simulate` process pinned to core 0 (`taskset -c 0`), CPU time by
# `perf stat -e task-clock`, N runs each, minimum and median. Two outputs: the scenario
# as shipped (11 columns) and the peer's single column (mast torque, the column
# bench/simulate_elastic_peer.py compares), written from the shipped file.
#   bench/one_core.sh [path/to/rotordrive] [runs]     (defaults: target/release/rotordrive, 30)
# Needs perf and taskset (linux-tools, util-linux).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:-$root/target/release/rotordrive}"
runs="${2:-30}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
shipped="$root/models/scenarios/uh60a_elastic_4rev.toml"
# The same scenario with only the mast torque in [output], the model path made absolute.
sed -e "s|^model = .*|model = \"$root/models/uh60a_elastic.toml\"|" \
  -e '/^nodes = /d' -e '/^rotors = /d' -e 's|^shafts = .*|shafts = ["mast"]|' \
  "$shipped" >"$out/mast.toml"

echo "| output | runs | load average | task-clock min [ms] | median [ms] | real-time factor (min / median) |"
echo "|---|---:|---:|---:|---:|---:|"
for entry in "the scenario's 11 columns|$shipped" "the peer's one column|$out/mast.toml"; do
  IFS='|' read -r name scenario <<<"$entry"
  load="$(cut -d' ' -f1 /proc/loadavg)"
  for _ in $(seq "$runs"); do
    perf stat -x, -e task-clock taskset -c 0 "$bin" simulate "$scenario" -o "$out/out.csv" --quiet \
      2>&1 >/dev/null | grep task-clock | cut -d, -f1
  done | sort -g | awk -v name="$name" -v runs="$runs" -v load="$load" '
    { t[NR] = $1 }
    END {
      min = t[1]; med = t[int((NR + 1) / 2)]
      printf "| %s | %d | %s | %.1f | %.1f | %.0fx / %.0fx |\n", name, runs, load, min, med, 20000 / min, 20000 / med
    }'
done
