#!/usr/bin/env bash
# The main job: installs and builds everything (scripts/setup.sh), then runs one closed-loop
# embodied episode -- three robots crossing among pedestrians, a cyclist and a car, planned by the
# shipped SAGE checkpoint -- and writes logs, a summary and a video to runs/main/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh build
out="${SAGE_MAIN_OUT:-runs/main}"
# --frame goal: each robot's samples are drawn with the scene turned so that its local goal lies
# along +x; in the world frame the shipped model drives at its trained speed only heading about
# east (docs/EMBODIED.md, "The frame the model samples in").
build/tools/sage_run \
  --scenario scenarios/crossing.json \
  --planner sage --checkpoint checkpoints/sage_sim_controlled.ckpt \
  --frame goal \
  --out "$out" \
  --record --progress --threads 1  # one thread: planning is small tensors, and a second thread
                                   # spinning against a busy core made a plan 10x slower here
echo "main job: logs, summary and video in $out/ (summary.json, log.jsonl, robots.csv, plans.jsonl, events.jsonl, episode.mp4)"
