#!/usr/bin/env bash
# Installs and builds everything (scripts/setup.sh), then runs the whole GoogleTest suite with ctest.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh build
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 900
