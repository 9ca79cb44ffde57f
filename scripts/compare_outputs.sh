#!/usr/bin/env bash
# Behaviour check for refactors: records the outputs of a fixed set of runs (every example
# scenario with Social Force, Constant Velocity and SAGE on one thread; SAGE open loop; the
# embodied smoke suite; every paper table on a tiny subset) from one build, and compares two such
# records byte for byte after dropping what may differ between builds and runs: the git
# revision, wall-clock times and latencies, the paths of the programs and the output folders.
#
#   scripts/compare_outputs.sh record BUILD_DIR OUT_DIR   # run everything, keep the outputs
#   scripts/compare_outputs.sh diff   OUT_A OUT_B         # exit 1 and list the files that differ
#   scripts/compare_outputs.sh check  BUILD_DIR REF_DIR   # record into a temporary folder, diff
#
# Environment: DURATION (simulated seconds per episode, default 8), TABLES (space-separated
# table names, default all), SKIP_RUNS=1, SKIP_SUITE=1, SKIP_TABLES=1. Needs jq.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

die() { echo "compare_outputs.sh: $*" >&2; exit 2; }
command -v jq > /dev/null || die "needs jq (apt-get install jq)"

# A program of the build, wherever the layout of the day puts it.
program() {
  local path
  path=$(find "$1" -type f -name "$2" -perm -u+x -not -path '*/CMakeFiles/*' | head -1)
  [[ -n "$path" ]] || die "$1: no program $2 (build it first)"
  echo "$path"
}

# Scenario files by name, wherever the layout of the day keeps the examples.
scenario_dir() {
  local d
  for d in scenarios mjcf/scenarios; do
    [[ -f "$root/$d/crossing.json" ]] && { echo "$d"; return; }
  done
  die "no example scenarios found"
}

record_runs() {
  for scenario in "$dir"/*.json; do
    local name
    name=$(basename "$scenario" .json)
    for planner in social_force constant_velocity sage; do
      local args=(--scenario "$scenario" --planner "$planner" --duration "$duration" --threads 1
                  --out "$out/run/$name.$planner")
      [[ "$planner" == sage ]] && args+=(--checkpoint "$checkpoint")
      echo "== run $name $planner"
      "$run" "${args[@]}" > "$out/run/$name.$planner.stdout" 2>&1 || echo "exit $?" \
        >> "$out/run/$name.$planner.stdout" || true
    done
  done 2> /dev/null
  echo "== run crossing sage open loop"
  "$run" --scenario "$dir/crossing.json" --planner sage --checkpoint "$checkpoint" --open-loop \
    --duration "$duration" --threads 1 --out "$out/run/crossing.sage_open_loop" \
    > "$out/run/crossing.sage_open_loop.stdout" 2>&1 \
    || echo "exit $?" >> "$out/run/crossing.sage_open_loop.stdout"
}

record() {
  local build out run tables embodied dir checkpoint duration
  build="$(cd "$1" && pwd)"
  mkdir -p "$2/run" "$2/tables"
  out="$(cd "$2" && pwd)"
  run=$(program "$build" sage_run)
  dir=$(scenario_dir)
  checkpoint=checkpoints/sage_sim_controlled.ckpt
  duration="${DURATION:-8}"
  cd "$root"
  [[ -n "${SKIP_RUNS:-}" ]] || record_runs
  if [[ -z "${SKIP_SUITE:-}" ]]; then
    embodied=$(program "$build" sage_embodied)
    echo "== embodied smoke suite"
    "$embodied" --config experiments/configs/embodied_smoke.json --checkpoint "$checkpoint" \
      --threads 1 --out "$out/embodied" > "$out/embodied.stdout" 2>&1 || true
  fi

  if [[ -z "${SKIP_TABLES:-}" ]]; then
    tables=$(program "$build" sage_tables)
    local names="${TABLES:-$("$tables" --list | awk '{print $1}')}"
    for table in $names; do
      echo "== table $table"
      "$tables" --table "$table" --subset 2 --samples 2 --threads 1 \
        --cache-dir "$out/.cache" --out "$out/tables/$table" > "$out/tables.$table.stdout" 2>&1 \
        || echo "exit $?" >> "$out/tables.$table.stdout"
    done
    rm -rf "$out/.cache"
  fi
  # What the programs print carries times and paths: keep only their exit lines.
  find "$out" -name '*.stdout' -exec sh -c 'grep "^exit " "$1" > "$1.exit" || true; rm "$1"' _ {} \;
  echo "recorded into $out"
}

# Drops every field that depends on the build, the clock or the folder, at any depth.
clock='git_revision|wall|_ms$|latency|timing|seconds|elapsed|date|created|started|finished|rate_per_s|fps|throughput|^out_dir$|^cells_dir$|^command$|^scenario_file$|^program$|runtime|^host|deadline_miss|real_time_factor'

normalize_json() {
  jq -cS --arg dir "$2" --arg clock "$clock" 'walk(
      if type == "object" then
        with_entries(select(.key | test($clock; "i") | not))
      elif type == "string" then gsub($dir; "OUT")
      else . end)' "$1"
}

# CSV and Markdown tables: columns whose header names a clock quantity are blanked, the git
# revision and the record folder replaced.
normalize_table() {
  sed -E "s#$2#OUT#g; s/git [0-9a-f]{7,40}(-dirty)?/git REV/g" "$1" | awk -v clock="$clock" '
    BEGIN { IGNORECASE = 1 }
    function header(n,   i) { split("", drop); for (i = 1; i <= n; ++i) if ($i ~ clock || $i ~ /runtime|latency|\(ms\)/) drop[i] = 1 }
    function blank(n,   i) { for (i = 1; i <= n; ++i) if (i in drop) $i = "-" }
    {
      if (index($0, "|") == 1) { FS = OFS = "|"; $0 = $0; if (!in_table) { header(NF); in_table = 1 } else blank(NF) }
      else if (index($0, ",") > 0) { FS = OFS = ","; $0 = $0; if (!csv_seen) { header(NF); csv_seen = 1 } else blank(NF) }
      else in_table = 0
      print
    }'
}

normalize() {  # file, record root
  case "$1" in
    *.json|*.jsonl) normalize_json "$1" "$2" ;;  # jq reads a JSON lines file record by record
    *.csv|*.md) normalize_table "$1" "$2" ;;
    *) sed "s#$2#OUT#g" "$1" ;;
  esac
}

diff_records() {
  local a b status=0 rel
  a="$(cd "$1" && pwd)"
  b="$(cd "$2" && pwd)"
  while IFS= read -r rel; do
    case "$rel" in *.mp4|*.png|*/frames/*) continue ;; esac
    if [[ ! -f "$b/$rel" ]]; then echo "only in $a: $rel"; status=1; continue; fi
    if ! cmp -s <(normalize "$a/$rel" "$a") <(normalize "$b/$rel" "$b"); then
      echo "differs: $rel"
      diff <(normalize "$a/$rel" "$a") <(normalize "$b/$rel" "$b") | head -6 | cut -c1-300 || true
      status=1
    fi
  done < <(cd "$a" && find . -type f | sort)
  while IFS= read -r rel; do
    [[ -f "$a/$rel" ]] || { echo "only in $b: $rel"; status=1; }
  done < <(cd "$b" && find . -type f | sort)
  local count
  count=$(cd "$a" && find . -type f | wc -l)
  if ((status == 0)); then echo "identical: $count files"; fi
  return $status
}

case "${1:-}" in
  record) [[ $# -eq 3 ]] || die "usage: record BUILD_DIR OUT_DIR"; record "$2" "$3" ;;
  diff) [[ $# -eq 3 ]] || die "usage: diff OUT_A OUT_B"; diff_records "$2" "$3" ;;
  check)
    [[ $# -eq 3 ]] || die "usage: check BUILD_DIR REF_DIR"
    tmp=$(mktemp -d)
    record "$2" "$tmp"
    diff_records "$3" "$tmp" ;;
  *) die "usage: compare_outputs.sh record|diff|check ..." ;;
esac
