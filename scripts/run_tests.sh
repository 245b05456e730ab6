#!/usr/bin/env bash
# The README's test command: set up, build, run every test that is not labelled "long".
# Pass "--all" to include the long ones.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh build
exclude=(-LE long)
[[ ${1:-} == --all ]] && exclude=()
# Leftover shared-memory segments of crashed DDS runs can confuse new participants.
rm -f /dev/shm/fastrtps_* /dev/shm/sem.fastrtps_* 2>/dev/null || true
ctest --test-dir build --output-on-failure -j "$(nproc)" "${exclude[@]}"
