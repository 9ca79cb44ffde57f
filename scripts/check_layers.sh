#!/usr/bin/env bash
# The layering of the source tree (root CMakeLists.txt, README "Layout"): every #include line of
# every header and source under a layer's folder may name only that layer and the layers below
# it, and the layers below LibTorch and MuJoCo may not include them. Run by ctest.
#
#   scripts/check_layers.sh [ROOT]     # exit 1 and one line per violation, 0 when clean
#   scripts/check_layers.sh --self-test  # plants violations in a scratch tree: they must be found
set -euo pipefail

# Each rule: "<files of the layer>;<what they may include>", both extended regexes; the first
# rule whose files match applies.
# The Torch-free part of sage_core: the planner API, data and simulation.
api='sage_core/(observation|plan|planner)\.h'
torch_free_core="$api|sage_core/data/|sage_core/sim/"

rules=(
  "^common/;^common/"
  "^world/;^(common|world)/"
  "^controllers/;^(common|world|controllers)/"
  "^mjcf/;^(common|world|mjcf)/"
  "^sage_core/(observation|plan|planner)\.(h|cc)$;^(common|world)/|^$api$"
  "^sage_core/data/;^(common|world)/|^$api$|^sage_core/data/"
  "^sage_core/sim/;^(common|world)/|^($torch_free_core)"
  "^sage_core/;^(common|world|sage_core)/"
  "^harness/;^(common|world|controllers|mjcf|harness)/|^($torch_free_core)"
  "^tools/;^(common|world|controllers|mjcf|sage_core|harness|experiments)/"
  "^experiments/;^(common|world|controllers|mjcf|sage_core|harness|experiments)/"
)
# layer -> the system headers it may not include.
no_torch='^(torch|ATen|c10)/'
no_mujoco='^mujoco/'
forbidden=(
  "^(common|world|controllers|mjcf)/;$no_torch|$no_mujoco"
  "^sage_core/(observation|plan|planner)\.(h|cc)$;$no_torch|$no_mujoco"
  "^sage_core/(data|sim)/;$no_torch|$no_mujoco"
  "^sage_core/;$no_mujoco"
  "^harness/;$no_torch"
)

check() {
  local root=$1 status=0 file line include rule layer allowed
  cd "$root"
  while IFS= read -r file; do
    while IFS=: read -r line include; do
      if [[ "$include" =~ ^[[:space:]]*#[[:space:]]*include[[:space:]]*\"([^\"]+)\" ]]; then
        include=${BASH_REMATCH[1]}
        # Headers generated into the build folder are no layer.
        [[ "$include" == */* ]] || continue
        for rule in "${rules[@]}"; do
          layer=${rule%%;*}
          allowed=${rule#*;}
          [[ "$file" =~ $layer ]] || continue
          if ! [[ "$include" =~ $allowed ]]; then
            echo "$file:$line: includes \"$include\", above its layer"
            status=1
          fi
          break
        done
      elif [[ "$include" =~ ^[[:space:]]*#[[:space:]]*include[[:space:]]*\<([^\>]+)\> ]]; then
        include=${BASH_REMATCH[1]}
        for rule in "${forbidden[@]}"; do
          layer=${rule%%;*}
          [[ "$file" =~ $layer ]] || continue
          if [[ "$include" =~ ${rule#*;} ]]; then
            echo "$file:$line: includes <$include>, which its layer may not use"
            status=1
          fi
          break
        done
      fi
    done < <(grep -n '^[[:space:]]*#[[:space:]]*include' "$file" || true)
  done < <(find common world controllers mjcf sage_core harness tools experiments \
             -type f \( -name '*.h' -o -name '*.cc' \) 2> /dev/null | sort)
  return $status
}

self_test() {
  local tmp out
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' RETURN
  mkdir -p "$tmp"/{common,world,sage_core/data,sage_core/model,harness}
  printf '#include "common/atomic_file.h"\n#include <string>\n' > "$tmp/world/fine.h"
  printf '#include "world/roles.h"\n#include <torch/torch.h>\n' > "$tmp/sage_core/model/fine.h"
  if ! check "$tmp" > /dev/null; then
    echo "self-test: a clean tree was rejected" >&2
    return 1
  fi
  printf '#include "harness/episode.h"\n' > "$tmp/world/upward.h"
  printf '#include "sage_core/model/sage_model.h"\n' > "$tmp/sage_core/data/torch_dep.cc"
  printf '#include <torch/torch.h>\n' > "$tmp/harness/torch.cc"
  printf '#include <mujoco/mujoco.h>\n' > "$tmp/common/mujoco.h"
  if out=$(check "$tmp"); then
    echo "self-test: planted violations were not found" >&2
    return 1
  fi
  local expected
  for expected in world/upward.h sage_core/data/torch_dep.cc harness/torch.cc common/mujoco.h; do
    if ! grep -q "^$expected:1:" <<< "$out"; then
      echo "self-test: the violation in $expected was not reported" >&2
      return 1
    fi
  done
  echo "self-test: 4 planted violations found, the clean files passed"
}

if [[ "${1:-}" == "--self-test" ]]; then
  self_test
else
  root="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
  if check "$root"; then
    echo "layers: every include stays within its layer or below"
  else
    exit 1
  fi
fi
