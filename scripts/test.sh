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

echo "== release build (-Werror)"
scripts/build.sh build/release -DCMAKE_BUILD_TYPE=Release -DTENDRIL_WERROR=ON
(cd build/release && ctest --output-on-failure -j2 --timeout 600 -LE python)

echo "== Python module (pytest: tests/python)"
python=$(sed -n 's/^Python3_EXECUTABLE:FILEPATH=//p' build/release/CMakeCache.txt)
rc=0
PYTHONPATH=build/release/python TENDRIL_BIN=build/release/app/tendril \
  "${python:-python3}" -m pytest -p no:cacheprovider -q tests/python || rc=$?
case $rc in
  0) ;;
  5) echo "tendril: pytest collected no tests in tests/python" >&2; exit 1 ;;
  *) echo "tendril: pytest failed (exit code $rc)" >&2; exit 1 ;;
esac

echo "== Python client (pytest against tendril serve on loopback)"
# pytest's exit code: 0 all passed; 1 failures, 5 no test collected (a broken test path), any
# other an internal or usage error: all but 0 fail the suite.
set +e
TENDRIL_BIN="$root/build/release/app/tendril" python3 -m pytest -q -p no:cacheprovider \
  clients/python/tests
pytest_rc=$?
set -e
if [ "$pytest_rc" -ne 0 ]; then
  echo "pytest failed with exit code $pytest_rc (5: no tests collected)" >&2
  exit 1
fi

echo "== AddressSanitizer + UBSan"
scripts/build.sh build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTENDRIL_WERROR=ON \
  -DTENDRIL_SANITIZE=address,undefined -DTENDRIL_BENCHMARKS=OFF -DTENDRIL_PYTHON=OFF
(cd build/asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  LSAN_OPTIONS=suppressions=$root/tests/lsan.supp \
  ctest --output-on-failure -j2 -L unit --timeout 900)

echo "== ThreadSanitizer (threaded tests: planner worker, device links and emulators)"
cmake -S . -B build/tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTENDRIL_WERROR=ON \
  -DTENDRIL_SANITIZE=thread -DTENDRIL_BENCHMARKS=OFF -DTENDRIL_PYTHON=OFF >build/tsan.configure.log 2>&1 ||
  { cat build/tsan.configure.log >&2; exit 1; }
cmake --build build/tsan -j"$(nproc)" --target tendril_devices_tests tendril_worker_tests
(cd build/tsan && TSAN_OPTIONS=halt_on_error=1 ctest --output-on-failure -L threaded \
  --timeout 900)

echo "== libFuzzer (bounded): NDI BX/TX, MSV2, robot YAML and interface command parsers"
scripts/fuzz.sh "${TENDRIL_FUZZ_SECONDS:-15}"
echo "== all tests passed"
