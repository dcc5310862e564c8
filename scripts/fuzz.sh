#!/usr/bin/env bash
# Builds the libFuzzer targets with clang + ASan/UBSan and runs each for a bounded time (an input
# that takes over 1 s counts as a hang and fails):
#   scripts/fuzz.sh [SECONDS_PER_TARGET]   (default 20)
# Crashes are written to build/fuzz/crashes/<target>/; the script fails if any target fails.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
seconds=${1:-20}
mkdir -p build
# -O2 -g, not the sanitizer builds' -O1 -g1: the runs are bounded in time, so the executions per
# second are what the stage buys, and clang gains only about 15 % of compile time at -O1 -g1
# (docs/ARCHITECTURE.md, Test stages).
CC=clang CXX=clang++ cmake -S . -B build/fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTENDRIL_FUZZ=ON -DTENDRIL_CORE_ONLY=ON -DTENDRIL_BENCHMARKS=OFF -DTENDRIL_PYTHON=OFF \
  -DTENDRIL_SANITIZE=address,undefined -DTENDRIL_SANITIZE_OPT="-O2 -g" \
  >build/fuzz.configure.log 2>&1 || {
  cat build/fuzz.configure.log >&2; exit 1; }
targets="ndi msv2 robot_yaml interface_command scenario_yaml recording points mesh"
cmake --build build/fuzz -j"$(nproc)" --target $(printf 'fuzz_%s ' $targets)
status=0
for t in $targets; do
  budget=$seconds
  # The interface's command parser and the file readers: bounded stages of their own (at most
  # 15 s each), so that the whole stage stays within about 2.5 minutes.
  case $t in ndi | msv2 | robot_yaml) ;; *) if [ "$budget" -gt 15 ]; then budget=15; fi ;; esac
  corpus=build/fuzz/corpus/$t crashes=build/fuzz/crashes/$t
  mkdir -p "$corpus" "$crashes"
  cp -n tests/fuzz/corpus/$t/* "$corpus"/ 2>/dev/null || true
  # Seeds from the repository's own files as well.
  case $t in
    robot_yaml) cp -n config/robots/*.yaml "$corpus"/ 2>/dev/null || true ;;
    scenario_yaml) cp -n config/scenarios/*.yaml "$corpus"/ 2>/dev/null || true ;;
    mesh) for f in assets/*.obj; do head -c 4096 "$f" >"$corpus/$(basename "$f")"; done ;;
    points) { printf '\000'; head -c 4000 assets/cloud-10k.xyz; } >"$corpus/cloud-10k.xyz" ;;
  esac
  echo "== fuzz_$t for ${budget}s"
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
      build/fuzz/tests/fuzz/fuzz_$t -max_total_time="$budget" -seed="${TENDRIL_FUZZ_SEED:-1}" -max_len=4096 -timeout=1 \
      -artifact_prefix="$crashes/" -print_final_stats=1 "$corpus" 2>build/fuzz/fuzz_$t.log; then
    echo "fuzz_$t FAILED; see build/fuzz/fuzz_$t.log and $crashes" >&2
    tail -40 build/fuzz/fuzz_$t.log >&2
    status=1
  else
    grep -E "stat::number_of_executed_units|cov:" build/fuzz/fuzz_$t.log | tail -2
  fi
done
exit $status
