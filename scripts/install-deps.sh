#!/usr/bin/env bash
# Installs papercraft's build and test dependencies from Debian 12 packages.
# Idempotent: does nothing but say so when everything is already installed.
# Runs apt-get as root, or through sudo when run by another user.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libceres-dev libcgal-dev libtbb-dev
  libcairo2-dev fonts-dejavu-core
  libnest2d-dev libpolyclipping-dev libnlopt-cxx-dev
  libcli11-dev nlohmann-json3-dev libtinygltf-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  poppler-utils libcgal-demo python3
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [ "$status" = "installed" ] || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} Debian packages already installed"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -q
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install-deps: done"
