#!/usr/bin/env bash
# Second README command: installs the dependencies, builds in Release and runs the whole test
# suite. Tests on real meshes use ../shared/meshes when it is there and skip, saying so, when not.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh

echo "test: building (Release) into build/release"
cmake --preset release >/dev/null
cmake --build --preset release

echo "test: running the test suite"
ctest --preset release -j "$(nproc)"
