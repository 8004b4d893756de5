#!/usr/bin/env bash
# The README's test command (and CI's, .ci/run): installs what is missing, checks the format, builds
# with warnings as errors and runs the tests, then the same under AddressSanitizer + UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
stage() { echo "== stickslip test: $* ($(date -u +%H:%M:%S))" >&2; }
stage setup;   bash scripts/setup.sh
stage format;  bash scripts/check_format.sh
stage release; cmake --preset release && cmake --build --preset release && ctest --preset release
stage asan;    cmake --preset asan && cmake --build --preset asan && ctest --preset asan
stage done
