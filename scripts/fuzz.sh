#!/usr/bin/env bash
# Builds the libFuzzer targets with clang + ASan/UBSan and runs each for a bounded time:
#   scripts/fuzz.sh [SECONDS_PER_TARGET]   (default 20)
# Crashes are written to build/fuzz/crashes/<target>/; the script fails if any target fails.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
seconds=${1:-20}
mkdir -p build
CC=clang CXX=clang++ cmake -S . -B build/fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTENDRIL_FUZZ=ON -DTENDRIL_CORE_ONLY=ON -DTENDRIL_BENCHMARKS=OFF -DTENDRIL_PYTHON=OFF \
  -DTENDRIL_SANITIZE=address,undefined >build/fuzz.configure.log 2>&1 || {
  cat build/fuzz.configure.log >&2; exit 1; }
cmake --build build/fuzz -j"$(nproc)" --target fuzz_ndi fuzz_msv2 fuzz_robot_yaml fuzz_interface_command
status=0
for t in ndi msv2 robot_yaml interface_command; do
  budget=$seconds
  # The interface's command parser: a bounded stage of its own (at most 15 s).
  if [ "$t" = interface_command ] && [ "$budget" -gt 15 ]; then budget=15; fi
  corpus=build/fuzz/corpus/$t crashes=build/fuzz/crashes/$t
  mkdir -p "$corpus" "$crashes"
  cp -n tests/fuzz/corpus/$t/* "$corpus"/ 2>/dev/null || true
  echo "== fuzz_$t for ${budget}s"
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
      build/fuzz/tests/fuzz/fuzz_$t -max_total_time="$budget" -seed="${TENDRIL_FUZZ_SEED:-1}" -max_len=4096 -timeout=10 \
      -artifact_prefix="$crashes/" -print_final_stats=1 "$corpus" 2>build/fuzz/fuzz_$t.log; then
    echo "fuzz_$t FAILED; see build/fuzz/fuzz_$t.log and $crashes" >&2
    tail -40 build/fuzz/fuzz_$t.log >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|cov:" build/fuzz/fuzz_$t.log | tail -2
  fi
done
exit $status
