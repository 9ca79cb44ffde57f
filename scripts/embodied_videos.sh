#!/usr/bin/env bash
# Records the paper's four qualitative cases and one SDD replay closed loop with SAGE
# (guided samples blue, the unguided samples of the same step drawn in red beside them with
# --show-unguided), writes each episode.mp4 under runs/embodied_videos/<case>/ and one PNG still
# per case (640x480, at most 250 KB) under docs/embodied/.
#
#   scripts/embodied_videos.sh [checkpoint] [build dir]
#
# Defaults: checkpoints/sage_sim_controlled_goal_frame.ckpt (the main job's) and build/. Set
# STILL_AT=<seconds> to choose the still's time (default 6 s) and THREADS=<n> for the planner's
# CPU threads (default 1); FRAME=world|goal, ARRIVAL=model|through and STRIDE=<n> plan as the main
# job does by default (goal, through, 20: docs/EMBODIED.md, "The main job's planner in the suite").
set -euo pipefail
cd "$(dirname "$0")/.."

checkpoint="${1:-checkpoints/sage_sim_controlled_goal_frame.ckpt}"
build="${2:-build}"
run="$build/tools/sage_run"
[[ -f "$checkpoint" ]] || { echo "embodied_videos.sh: $checkpoint: no such checkpoint" >&2; exit 2; }
[[ -x "$run" ]] || { echo "embodied_videos.sh: $run: not built (cmake --build $build --target sage_run)" >&2; exit 2; }

fps=10
still_at="${STILL_AT:-6}"
threads="${THREADS:-1}"
sample_frame="${FRAME:-goal}"
[[ "$sample_frame" == world || "$sample_frame" == goal ]] || { echo "embodied_videos.sh: FRAME: '$sample_frame' is not world or goal" >&2; exit 2; }
arrival="${ARRIVAL:-through}"
[[ "$arrival" == model || "$arrival" == through ]] || { echo "embodied_videos.sh: ARRIVAL: '$arrival' is not model or through" >&2; exit 2; }
stride="${STRIDE:-20}"
[[ "$stride" =~ ^[1-9][0-9]*$ ]] || { echo "embodied_videos.sh: STRIDE: '$stride' is not a positive integer" >&2; exit 2; }
still_frame=$(printf 'frame_%06d.png' $((still_at * fps)))
out_root=runs/embodied_videos
mkdir -p "$out_root" docs/embodied

cases=(bottleneck_yielding multi_robot_crossing vehicle_clearance dense_merging sdd_replay)
for name in "${cases[@]}"; do
  scenario="scenarios/cases/$name.json"
  out="$out_root/$name"
  entities=scenario
  [[ "$name" == sdd_replay ]] && entities=replay
  echo "== $name"
  "$run" --scenario "$scenario" --planner sage --checkpoint "$checkpoint" --out "$out" \
    --entities "$entities" --threads "$threads" --frame "$sample_frame" --arrival "$arrival" --stride "$stride" \
    --record --show-unguided \
    --fps "$fps" --width 640 --height 480 --png-every $((still_at * fps)) || {
    rc=$?
    # 3: the episode ran and failed (recorded); anything else is an error.
    [[ $rc -eq 3 ]] || exit $rc
  }
  frame="$out/frames/$still_frame"
  [[ -f "$frame" ]] || frame=$(ls "$out"/frames/frame_*.png | tail -1)
  still="docs/embodied/$name.png"
  cp "$frame" "$still"
  if (( $(stat -c %s "$still") > 250000 )); then
    # A 256-colour palette keeps the overlays legible and the file small.
    ffmpeg -loglevel error -y -i "$frame" -vf "split[a][b];[a]palettegen=max_colors=256[p];[b][p]paletteuse" \
      "$still"
  fi
  echo "$still: $(stat -c %s "$still") bytes; video $out/episode.mp4"
done
