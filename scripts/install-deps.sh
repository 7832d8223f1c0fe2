#!/usr/bin/env bash
# Installs everything dem2d needs on a fresh Debian machine (run as root, or with sudo available).
# A no-op when the packages are already present.
set -euo pipefail
packages=(
  build-essential cmake pkg-config clang-format
  libhdf5-dev hdf5-tools libeigen3-dev libboost-program-options-dev libfftw3-dev
  libgtest-dev libcairo2-dev nlohmann-json3-dev
  lammps
  python3-numpy python3-h5py python3-mdanalysis python3-matplotlib
  time
  snakemake slurm-wlm munge   # the sweep workflow (workflow/), and its test on a local Slurm cluster
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
