#!/usr/bin/env bash
# The whole test suite, from a fresh clone: Debian packages, a -Werror Release build with all
# tests and benchmarks built, the unit tests again under AddressSanitizer + UBSan, and the
# threaded tests under ThreadSanitizer, and the protocol parsers under libFuzzer for a bounded time;
# the Python module's pytest suite after the release tests.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/deps.sh
mkdir -p build

# Each stage's header, and its wall time when the next begins; the list again at the end
# (docs/ARCHITECTURE.md, Test stages).
stage_name="" stage_start=$SECONDS stage_times=""
stage() {
  if [ -n "$stage_name" ]; then
    stage_times+=$(printf '%6d s  %s' $((SECONDS - stage_start)) "$stage_name")$'\n'
  fi
  stage_name=$1 stage_start=$SECONDS
  [ -z "$1" ] || echo "== $1"
}

stage "release build (-Werror)"
scripts/build.sh build/release -DCMAKE_BUILD_TYPE=Release -DTENDRIL_WERROR=ON
stage "release tests (ctest -LE python)"
(cd build/release && ctest --output-on-failure -j2 --timeout 600 -LE python)

# pytest on a folder with Debian's interpreter (the one python3-numpy, python3-zmq and pytest are
# installed for, as the module's build found it; not whatever python3 comes first on PATH). Its
# exit code: 0 passed, 5 collected nothing (a broken path), any other a failure or an internal
# error: all but 0 fail the suite.
python=$(sed -n 's/^Python3_EXECUTABLE:FILEPATH=//p' build/release/CMakeCache.txt)
python=${python:-/usr/bin/python3}
run_pytest() {
  local rc=0
  PYTHONPATH=build/release/python TENDRIL_BIN="$root/build/release/app/tendril" \
    "$python" -m pytest -p no:cacheprovider -q "$1" || rc=$?
  case $rc in
    0) ;;
    5) echo "tendril: pytest collected no tests in $1" >&2; exit 1 ;;
    *) echo "tendril: pytest failed in $1 (exit code $rc)" >&2; exit 1 ;;
  esac
}
stage "Python module (pytest: tests/python)"
run_pytest tests/python
stage "Python client (pytest: clients/python/tests, against tendril serve on loopback)"
run_pytest clients/python/tests

stage "AddressSanitizer + UBSan: build"
# Compiled at -O1 -g1 (TENDRIL_SANITIZE_OPT, docs/ARCHITECTURE.md, Test stages). Only what
# `ctest -L unit` runs: the unit-test executables and the tendril binary that the CLI tests drive
# (not the GUI's Xvfb suite, which is not run under the sanitizers).
cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTENDRIL_WERROR=ON \
  -DTENDRIL_SANITIZE=address,undefined -DTENDRIL_BENCHMARKS=OFF -DTENDRIL_PYTHON=OFF \
  >build/asan.configure.log 2>&1 || { cat build/asan.configure.log >&2; exit 1; }
cmake --build build/asan -j"$(nproc)" --target tendril tendril_core_tests tendril_calibrate_tests \
  tendril_devices_tests tendril_render_tests tendril_worker_tests tendril_app_tests tendril_cli_tests
stage "AddressSanitizer + UBSan: ctest -L unit"
(cd build/asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  LSAN_OPTIONS=suppressions=$root/tests/lsan.supp \
  ctest --output-on-failure -j2 -L unit --timeout 900)

stage "ThreadSanitizer (threaded tests: planner worker, device links and emulators): build"
cmake -S . -B build/tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTENDRIL_WERROR=ON \
  -DTENDRIL_SANITIZE=thread -DTENDRIL_BENCHMARKS=OFF -DTENDRIL_PYTHON=OFF >build/tsan.configure.log 2>&1 ||
  { cat build/tsan.configure.log >&2; exit 1; }
cmake --build build/tsan -j"$(nproc)" --target tendril_devices_tests tendril_worker_tests
stage "ThreadSanitizer: ctest -L threaded"
(cd build/tsan && TSAN_OPTIONS=halt_on_error=1 ctest --output-on-failure -L threaded \
  --timeout 900)

stage "libFuzzer (bounded): NDI BX/TX, MSV2, robot YAML and interface command parsers"
scripts/fuzz.sh "${TENDRIL_FUZZ_SECONDS:-15}"
stage ""
echo "== stage times"
printf '%s' "$stage_times"
echo "== all tests passed"
