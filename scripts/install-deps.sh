#!/usr/bin/env bash
# Installs the Debian 12 packages odibr builds and tests with. Idempotent: installs only
# what is missing, and uses sudo only when not already root.
#   install-deps.sh        what `make test`, `make test-asan` and `make test-tsan` need (gcc's
#                          sanitizers; Blender for `odibr blender` and its tests; curl and xz
#                          for the oneTBB source test-tsan builds)
#   install-deps.sh demo   what the odibr binary alone builds with (`make demo`)
#   install-deps.sh fuzz   also clang and its libFuzzer runtime, for `make fuzz`
#   install-deps.sh deb    also what `cpack -G DEB` runs (dpkg-shlibdeps, file)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libembree-dev libopenimageio-dev openimageio-tools libopenexr-dev libpng-dev libtbb-dev
  libeigen3-dev nlohmann-json3-dev libcli11-dev
  libopenmpi-dev openmpi-bin
)
# The tests, benchmarks and Python module, and what the tests run.
test_packages=(
  libgtest-dev libgmock-dev libbenchmark-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
  blender
  curl xz-utils
)
case "${1:-}" in
  demo) ;;
  fuzz) packages+=("${test_packages[@]}" clang libclang-rt-dev) ;;
  deb) packages+=("${test_packages[@]}" dpkg-dev file) ;;
  *) packages+=("${test_packages[@]}") ;;
esac

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "odibr: installing missing Debian packages: ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
