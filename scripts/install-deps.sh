#!/usr/bin/env bash
# Installs galm's build and test dependencies (Debian packages only), if any is missing.
# Safe to run again: it does nothing when everything is installed.
set -euo pipefail
packages=(
  cmake make g++ ccache
  libocct-foundation-dev libocct-modeling-data-dev libocct-modeling-algorithms-dev
  libocct-data-exchange-dev libocct-ocaf-dev libtbb-dev
  libgmsh-dev libtet1.5-dev libeigen3-dev libgtest-dev
  libcli11-dev nlohmann-json3-dev libyaml-cpp-dev libmuparser-dev libcgal-dev libboost-dev
  libcgns-dev   # the CGNS writer
  libssl-dev    # SHA-256 (libcrypto) for the batch ledger
  libopenmpi-dev openmpi-bin  # galm batch as an MPI task farm (mpirun), and its test
  chromium      # headless, for the test of the HTML report
  cgns-convert  # cgnscheck, for the tests of the CGNS writer
  openfoam      # checkMesh, for the tests of the OpenFOAM writer
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
else
  SUDO=
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
