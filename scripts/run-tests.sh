#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: dependencies, build, every CTest
# test, then the fuzz targets for a bounded time. Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
FUZZ_SECONDS="${FUZZ_SECONDS:-60}"

scripts/install-deps.sh
scripts/build.sh
# Tests against real servers (jackd, Ardour, Xvfb) can lose a race on a loaded machine:
# a failed test gets one more run, and the log keeps both.
(cd build && ctest --output-on-failure -j"$(nproc)" --timeout 900 --repeat until-pass:2)
scripts/run-fuzzers.sh "$FUZZ_SECONDS"
