#!/usr/bin/env bash
# Installs the Debian packages hps needs to build, test, benchmark and plot.
# Idempotent: does nothing when everything is present. Needs root or
# password-less sudo to install; otherwise prints what to install and fails.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libeigen3-dev libnlopt-cxx-dev libtbb-dev libspdlog-dev
  libboost-dev libboost-math-dev
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin
  python3 python3-matplotlib
  # bench only: bench/scipy_reference.py, the independent scipy reference
  python3-numpy python3-scipy
  # NetCDF-4 result files (engine/io/netcdf_file.cpp)
  libnetcdf-dev
  # the Python module (tools/python/), its tests and the example notebook
  pybind11-dev python3-dev python3-xarray python3-netcdf4 python3-sympy python3-tqdm
  python3-pytest python3-nbclient python3-nbformat python3-ipykernel python3-openturns
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup: installing missing Debian packages: ${missing[*]}" >&2
if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
  as_root=(sudo -n)
else
  echo "setup: cannot install packages: not root and no password-less sudo." >&2
  echo "setup: ask an administrator to run:" >&2
  echo "  apt-get update && apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -q >&2
"${as_root[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}" >&2
