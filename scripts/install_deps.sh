#!/usr/bin/env bash
# Install fedem's build and test dependencies from Debian 12 packages (skips those present).
set -euo pipefail
packages=(build-essential cmake libeigen3-dev libyaml-cpp-dev libhdf5-dev hdf5-tools
          libboost-program-options-dev libgtest-dev libgmock-dev libbenchmark-dev
          python3-h5py python3-matplotlib python3-numpy)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
