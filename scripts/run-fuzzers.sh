#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (build-fuzz/) and runs each for SECONDS,
# starting from the seed corpus in tests/fuzz/corpus. Fails on any crash. A unit may take
# 30 s: solving a whole kit (fuzz_kit_solve) takes about 5 s of CPU in this unoptimised build,
# more on a busy machine; fuzz_kit parses only.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DVDRUM_FUZZ=ON \
  -DVDRUM_BUILD_PLUGINS=OFF -DVDRUM_BUILD_VISUALIZER=OFF -DVDRUM_BUILD_TOOLS=OFF -DVDRUM_BUILD_TESTS=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)" >/dev/null

status=0
for target in build-fuzz/bin/fuzz_*; do
  name="$(basename "$target")"
  seeds="tests/fuzz/corpus/${name#fuzz_}"
  seeds="${seeds%_solve}"  # fuzz_kit_solve starts from fuzz_kit's seeds
  work="build-fuzz/corpus/${name#fuzz_}"
  mkdir -p "$work"
  [ -d "$seeds" ] && cp -n "$seeds"/* "$work"/ 2>/dev/null || true
  log="build-fuzz/$name.log"
  if "$target" -max_total_time="$seconds" -rss_limit_mb=1024 -malloc_limit_mb=512 -timeout=30 \
      -print_final_stats=1 -artifact_prefix="build-fuzz/$name-" "$work" >"$log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    echo "fuzz $name: no crash in ${seconds} s, $runs executions"
  else
    echo "fuzz $name: FAILED (see $log)"; tail -40 "$log"; status=1
  fi
done
exit $status
