#!/usr/bin/env bash
# Installs the dependencies, configures and builds with the default preset.
# Used by the README's two commands and by .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
cmake --preset default
cmake --build --preset default -j "$(nproc)"
