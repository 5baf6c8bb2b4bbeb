#!/usr/bin/env bash
# Every speed goal of the issues, timed as a user runs it: the whole `rotordrive`
# process (reading, preparation and output included), three runs each, with the load
# average before each case. Prints the Markdown rows of BENCHMARKS.md.
#   bench/speed_goals.sh [path/to/rotordrive]      (default target/release/rotordrive)
# Build first: cargo build --release. The LQR comparison with python-control needs its
# peers in the same run: bench/run_lqr.sh.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${1:-$root/target/release/rotordrive}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
cd "$root"

# name | simulated seconds (0: not a simulation) | arguments
cases=(
  "141-speed UH-60A fan plot (issue 3)|0|campbell models/uh60a_elastic.toml --speed 0.75:1.10:0.0025 --harmonics 1-8 --format json -o $out/fan.json"
  "20 s UH-60A elastic blades at 1 ms (issue 4)|20|simulate models/scenarios/uh60a_elastic_4rev.toml -o $out/e.csv --quiet"
  "20 s UH-60A rigid-blade drive train, automatic substeps|20|simulate models/scenarios/uh60a_4rev.toml -o $out/r.csv --quiet"
  "100 s one T700 + governor, 1 ms (issue 7)|100|engine models/engines/t700.toml --transient --duration 100 --load-step 0.5,0.8 -o $out/y.csv"
  "20 s UH-60A + two engines, engine failure, substeps = 1 (issue 7)|20|simulate bench/models/uh60a_engine_failure_substeps1.toml -o $out/f1.csv --quiet"
  "the same, automatic substeps|20|simulate models/scenarios/uh60a_engine_failure.toml -o $out/f.csv --quiet"
  "20 x 20 optimum-speed map, 46 speeds per point (issue 5)|0|performance models/uh60a_rotor.toml --map --format json -o $out/map.json"
)

echo "| case | command | load average | wall [s] | CPU user [s] | real-time factor (wall) |"
echo "|---|---|---:|---:|---:|---:|"
for entry in "${cases[@]}"; do
  IFS='|' read -r name simulated args <<<"$entry"
  load="$(cut -d' ' -f1 /proc/loadavg)"
  walls=() users=()
  for _ in 1 2 3; do
    # shellcheck disable=SC2086
    /usr/bin/time -f "%e %U" -o "$out/time" "$bin" $args >/dev/null 2>"$out/err" || {
      echo "failed: $bin $args" >&2
      cat "$out/err" >&2
      exit 1
    }
    read -r w u <"$out/time"
    walls+=("$w") users+=("$u")
  done
  range() { printf '%s\n' "$@" | sort -g | sed -n '1p;$p' | paste -sd- -; }
  wall="$(range "${walls[@]}")" user="$(range "${users[@]}")"
  factor="-"
  if [ "$simulated" != 0 ]; then
    fast="$(printf '%s\n' "${walls[@]}" | sort -g | head -1)"
    slow="$(printf '%s\n' "${walls[@]}" | sort -g | tail -1)"
    factor="$(awk -v s="$simulated" -v a="$slow" -v b="$fast" 'BEGIN { printf "%.0f-%.0fx", s / a, s / b }')"
  fi
  shown="${args//$out\//}"
  echo "| $name | \`rotordrive $shown\` | $load | $wall | $user | $factor |"
done
