#!/usr/bin/env bash
# The main job, from a fresh clone: Debian packages, a Release build, then the GUI when a
# display exists, else a headless demo that prints results (and writes screenshots when the
# renderer is built).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
scripts/deps.sh
mkdir -p build
scripts/build.sh build/release -DCMAKE_BUILD_TYPE=Release
bin=build/release/app/tendril
if [ -n "${DISPLAY:-}" ] && "$bin" gui --help >/dev/null 2>&1; then
  exec "$bin" gui "$@"
fi
echo "== no display: headless demo (a1-moving-obstacles, frames every 2 s in out/demo)" >&2
mkdir -p out/demo
"$bin" run --scenario a1-moving-obstacles --screenshots out/demo --every 2 "$@"
echo "== frames: $(ls out/demo | wc -l) PNGs in $root/out/demo" >&2
