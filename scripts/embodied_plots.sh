#!/usr/bin/env bash
# Plots of an embodied run (sage_embodied --merge output): success, SVR, tracking error and
# executed yaw-rate violations against N_r, one line per planner, as PNG via gnuplot.
#
#   scripts/embodied_plots.sh [run folder] [output folder]
#
# Defaults: runs/embodied/main_subset and docs/embodied.
set -euo pipefail
cd "$(dirname "$0")/.."
run="${1:-runs/embodied/main_subset}"
out="${2:-docs/embodied}"
csv="$run/embodied_by_planner_nr.csv"
[[ -f "$csv" ]] || { echo "embodied_plots.sh: $csv: no such file (run sage_embodied --merge)" >&2; exit 2; }
mkdir -p "$out"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# One data file per planner: n_robots, then mean and ci95 of each plotted metric.
metrics=(success svr mean_tracking_error yaw_rate_violation_rate)
awk -F, -v dir="$tmp" -v list="${metrics[*]}" '
  NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; n = split(list, m, " "); next }
  $3 != "all" {
    line = $3
    for (k = 1; k <= n; ++k) {
      mean = $(col[m[k] "_mean"]); ci = $(col[m[k] "_ci95"])
      line = line " " (mean == "" ? "NaN" : mean) " " (ci == "" ? 0 : ci)
    }
    print line > (dir "/" $1 ".dat")
    if (!($1 in seen)) { seen[$1] = 1; order = order " " $1 }
  }
  END { print order > (dir "/planners") }' "$csv"

plot_cmd() {  # $1: column of the mean
  local cmd="" first=1
  for p in $(cat "$tmp/planners"); do
    [[ $first -eq 1 ]] || cmd+=", "
    cmd+="'$tmp/$p.dat' using 1:$1:$(($1 + 1)) with yerrorlines title '${p//_/ }'"
    first=0
  done
  echo "$cmd"
}

title=$(basename "$run")
title=${title//_/ }
gnuplot <<GP
set terminal pngcairo size 960,720 font ",10"
set output "$out/by_nr.png"
set multiplot layout 2,2 title "Embodied suite ${title}: mean and 95% CI over episodes"
set xlabel "N_r"
set key top left font ",8"
set grid
set xrange [0:*]
set yrange [0:1]
set ylabel "success"
plot $(plot_cmd 2)
set ylabel "SVR (executed)"
plot $(plot_cmd 4)
set yrange [0:*]
set ylabel "tracking error (m)"
plot $(plot_cmd 6)
set yrange [0:1]
set ylabel "executed yaw-rate violations"
plot $(plot_cmd 8)
unset multiplot
GP
echo "$out/by_nr.png: $(stat -c %s "$out/by_nr.png") bytes"
