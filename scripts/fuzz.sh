#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz/ (clang, ASan + UBSan) into build-fuzz/ and runs
# each for SECONDS (default 600) on a corpus seeded from the shipped files of its kind.
# Findings (crash-*, timeout-*, oom-*) land in runs/fuzz/<target>/findings/; turn each into a
# regression test. A release check, not part of CI (time).
#   scripts/fuzz.sh [SECONDS] [TARGET...]     e.g. scripts/fuzz.sh 60 scenario_fuzz
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds=${1:-600}
shift || true
all=(json_document_fuzz scenario_fuzz plan_file_fuzz observation_fuzz checkpoint_fuzz
     train_config_fuzz suite_config_fuzz table_spec_fuzz)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")
case "$seconds" in '' | *[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number, got '$seconds'" >&2; exit 2 ;; esac

scripts/setup.sh --deps-only
if ! dpkg -s clang libfuzzer-14-dev > /dev/null 2>&1; then
  apt-get update -qq && apt-get install -y -qq clang libfuzzer-14-dev > /dev/null
fi
# LibTorch runs on GNU OpenMP: clang is told to use it instead of its own runtime.
gomp=$(gcc -print-file-name=libgomp.so)
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSAGE_FUZZ=ON \
  -DSAGE_BUILD_TESTS=OFF -DSAGE_BUILD_BENCHMARKS=OFF \
  -DOpenMP_CXX_FLAGS=-fopenmp=libgomp -DOpenMP_CXX_LIB_NAMES=gomp -DOpenMP_gomp_LIBRARY="$gomp" \
  > /dev/null
cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]}"

seed_files() {  # the shipped inputs of a target's kind
  case "$1" in
    json_document_fuzz) ls experiments/configs/*.json scenarios/*.json ;;
    scenario_fuzz) ls scenarios/*.json scenarios/cases/*.json ;;
    plan_file_fuzz) ls tests/fuzz/corpus/plan_file/* ;;
    observation_fuzz) ls tests/fuzz/corpus/observation/* ;;
    checkpoint_fuzz) ls checkpoints/tables/*.ckpt | head -2 ;;
    train_config_fuzz) ls experiments/configs/train_*.json ;;
    suite_config_fuzz) ls experiments/configs/embodied_*.json ;;
    table_spec_fuzz) ls experiments/configs/tables/*.json ;;
  esac
}

export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for target in "${targets[@]}"; do
  dir=runs/fuzz/$target
  mkdir -p "$dir/corpus" "$dir/findings"
  for f in $(seed_files "$target" 2> /dev/null); do cp -n "$f" "$dir/corpus/" 2> /dev/null || true; done
  echo "fuzz.sh: $target for ${seconds} s ($(ls "$dir/corpus" | wc -l) corpus files)"
  set +e
  build-fuzz/tests/fuzz/$target "$dir/corpus" -max_total_time="$seconds" -max_len=1048576 \
    -timeout=10 -rss_limit_mb=4096 -artifact_prefix="$dir/findings/" -print_final_stats=1 \
    > "$dir/log.txt" 2>&1
  status=$?
  set -e
  grep -E "^(stat::number_of_executed_units|stat::average_exec_per_sec|Done)" "$dir/log.txt" || true
  if [ $status -ne 0 ]; then
    echo "fuzz.sh: $target: FINDING (exit $status), see $dir/log.txt and $dir/findings/" >&2
    exit 1
  fi
done
echo "fuzz.sh: no findings"
