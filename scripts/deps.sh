#!/usr/bin/env bash
# Installs the Debian 12 packages Tendril builds and tests with (docs/ARCHITECTURE.md, Dependencies). Idempotent: does
# nothing when everything is present. As root it runs apt-get; otherwise it prints the command.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libyaml-cpp-dev libcli11-dev libstb-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libompl-dev libfcl-dev
  libzmq3-dev cppzmq-dev nlohmann-json3-dev python3-zmq python3-pytest
  libceres-dev libzstd-dev
  libglfw3-dev libosmesa6-dev libassimp-dev libimgui-dev python3-glad
  libspnav-dev libx11-dev
  xvfb xauth xdotool
  clang libclang-rt-14-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-distributed
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
cmd="apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then
  echo "tendril: installing Debian packages: ${missing[*]}" >&2
  bash -c "$cmd"
else
  echo "tendril: missing Debian packages. Run as root:" >&2
  echo "  sudo bash -c '$cmd'" >&2
  exit 1
fi
