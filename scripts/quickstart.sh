#!/usr/bin/env bash
# First README command: installs the dependencies, builds papercraft in Release and turns a real
# sample mesh (the elephant from Debian's libcgal-demo package) into a paper-craft kit.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh

echo "quickstart: building (Release) into build/release"
cmake --preset release >/dev/null
cmake --build --preset release

sample_dir=build/samples
mkdir -p "$sample_dir"
if [ ! -f "$sample_dir/data/meshes/elephant.off" ]; then
  echo "quickstart: extracting elephant.off from /usr/share/doc/libcgal-demo/data.tar.gz"
  tar -xzf /usr/share/doc/libcgal-demo/data.tar.gz -C "$sample_dir" data/meshes/elephant.off
fi

echo "quickstart: running papercraft on elephant.off"
build/release/bin/papercraft "$sample_dir/data/meshes/elephant.off" -o elephant-papercraft
echo "quickstart: the kit is in elephant-papercraft/ (report.json lists what was made)"
