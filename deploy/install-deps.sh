#!/usr/bin/env bash
# Installs every Debian 12 package the EDL simulator needs to build, test and
# run its default scenario. Idempotent and non-interactive: packages already
# present are left alone; nothing is downloaded from outside Debian's archive.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  # libFuzzer targets (fuzz/, the `fuzz` preset, ctest -R fuzz): clang and its runtime
  clang-14 libclang-rt-14-dev
  # DDS: Fast DDS 2.9, Fast CDR, the IDL code generator (a Java program; needs cpp for includes)
  libfastrtps-dev libfastcdr-dev fastddsgen cpp default-jre-headless
  # numerics and configuration
  libeigen3-dev libsundials-dev libyaml-cpp-dev libcli11-dev
  # logging, JSON for summaries
  libspdlog-dev libfmt-dev nlohmann-json3-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  # state-machine picture: libgvc/libcgraph and the dot/svg plugins
  graphviz libgraphviz-dev
  # terrain: DEMs read through GDAL (GeoTIFF, PDS, ...)
  libgdal-dev gdal-bin
  # multi-host tests (network namespaces), process tools used by tests
  iproute2 procps psmisc python3
  # packet loss on a test link between namespaces (terrain_patch_netns)
  nftables
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
