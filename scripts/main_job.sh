#!/usr/bin/env bash
# The main job: installs and builds everything (scripts/setup.sh), then runs one closed-loop
# embodied episode -- three robots crossing among pedestrians, a cyclist and a car, planned by the
# shipped SAGE checkpoint -- and writes logs, a summary and a video to runs/main/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh build
out="${SAGE_MAIN_OUT:-runs/main}"
# --frame goal: each robot's samples are drawn with the scene turned so that its local goal lies
# along +x (the model was fine-tuned in those frames); in the world frame the controlled model
# drives at its trained speed only heading about east (docs/EMBODIED.md, "The frame the model
# samples in"). --arrival through: the goal the model sees stays a lookahead ahead, through the
# final goal, so that the robot does not crawl to a stop short of it ("Arrival"). --stride 20:
# 5 reverse steps instead of the paper's 10, half the plan's time at the suite's success
# (docs/PERFORMANCE.md, "The main job's reverse steps").
build/tools/sage_run \
  --scenario scenarios/crossing.json \
  --planner sage --checkpoint checkpoints/sage_sim_controlled_goal_frame.ckpt \
  --frame goal --arrival through --stride 20 \
  --out "$out" \
  --record --progress --threads 1  # one thread: planning is small tensors, and a second thread
                                   # spinning against a busy core made a plan 10x slower here
echo "main job: logs, summary and video in $out/ (summary.json, log.jsonl, robots.csv, plans.jsonl, events.jsonl, episode.mp4)"
