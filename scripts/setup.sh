#!/usr/bin/env bash
# Installs, from Debian 12's packages, whatever the build, the tests and the tools need and is missing.
# Idempotent: a second run installs nothing. Needs root (or sudo) only when something is missing.
set -euo pipefail

packages=(
    cmake g++ ninja-build pkgconf
    libopenimageio-dev openimageio-tools libopenexr-dev openexr
    libopencolorio-dev opencolorio-tools
    libembree-dev libcli11-dev libtbb-dev libtinygltf-dev nlohmann-json3-dev
    libgtest-dev libbenchmark-dev zlib1g-dev libzstd-dev libtomlplusplus-dev fonts-dejavu-core
    libpng-dev libfreetype-dev
    clang-format-14 zstd
)
# Extra tools a script may ask for: `scripts/setup.sh fuzz` adds clang and libFuzzer's runtime.
if [[ "${1:-}" == "fuzz" ]]; then
    packages+=(clang-14 libclang-rt-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
    echo "setup: all ${#packages[@]} packages present"
    exit 0
fi

echo "setup: installing ${missing[*]}"
sudo=""
if [[ $(id -u) -ne 0 ]]; then
    sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
