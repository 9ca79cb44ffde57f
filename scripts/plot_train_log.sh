#!/usr/bin/env bash
# Plots the loss of a sage_train log (train_log.jsonl) against the training step as a PNG.
# Usage: scripts/plot_train_log.sh runs/train_sim_cpu/train_log.jsonl out.png [title]
set -euo pipefail
log="$1"; png="$2"; title="${3:-$(basename "$(dirname "$log")")}"
[[ -r "$log" ]] || { echo "plot_train_log: $log: cannot read" >&2; exit 2; }
data=$(mktemp)
trap 'rm -f "$data"' EXIT
sed -n 's/.*"loss":\([-0-9.e+]*\).*"step":\([0-9]*\).*/\2 \1/p' "$log" > "$data"
[[ -s "$data" ]] || { echo "plot_train_log: $log: no records with loss and step" >&2; exit 2; }
gnuplot <<GP
set terminal pngcairo size 800,480 noenhanced
set output "$png"
set title "$title: training loss"
set xlabel "step (batch 128)"
set ylabel "noise-prediction MSE"
set grid
plot "$data" using 1:2 with linespoints pt 7 ps 0.5 title "loss"
GP
echo "plot_train_log: wrote $png"
