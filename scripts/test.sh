#!/usr/bin/env bash
# The whole test suite, from a fresh clone: Debian packages, a -Werror Release build with all
# tests and benchmarks built, the unit tests again under AddressSanitizer + UBSan, and the
# threaded tests under ThreadSanitizer.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/deps.sh
mkdir -p build

echo "== release build (-Werror)"
scripts/build.sh build/release -DCMAKE_BUILD_TYPE=Release -DTENDRIL_WERROR=ON
(cd build/release && ctest --output-on-failure -j2 --timeout 600)

echo "== AddressSanitizer + UBSan"
scripts/build.sh build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTENDRIL_WERROR=ON \
  -DTENDRIL_SANITIZE=address,undefined -DTENDRIL_BENCHMARKS=OFF
(cd build/asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  LSAN_OPTIONS=suppressions=$root/tests/lsan.supp \
  ctest --output-on-failure -j2 -L unit --timeout 900)

if [ -f tests/tsan.list ] || grep -rqs threaded tests/CMakeLists.txt; then
  echo "== ThreadSanitizer (threaded tests)"
  scripts/build.sh build/tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTENDRIL_WERROR=ON \
    -DTENDRIL_SANITIZE=thread -DTENDRIL_BENCHMARKS=OFF
  (cd build/tsan && TSAN_OPTIONS=halt_on_error=1 ctest --output-on-failure -L threaded \
    --timeout 900 --no-tests=ignore)
fi
echo "== all tests passed"
