#!/usr/bin/env bash
# Installs the Debian 12 packages hydroshell needs, only those missing (apt-get needs root).
set -euo pipefail
packages=(gcc clang libclang-rt-dev cppcheck clang-format meson ninja-build pkg-config cmake python3
          libsundials-dev libsuitesparse-dev libhdf5-dev libconfig-dev libudunits2-dev libopenblas-serial-dev
          libopenmpi-dev openmpi-bin python3-h5py python3-numpy python3-matplotlib netcdf-bin
          python3-xarray python3-pandas python3-h5netcdf python3-netcdf4)
# libopenblas-serial-dev: LAPACK and BLAS (OpenBLAS, single-threaded) for the exponential integrator.
# python3-h5py, python3-matplotlib and netcdf-bin (ncdump) are for tools/ and the tests; they run
# with /usr/bin/python3. clang, cppcheck and clang-format are for the test suite's second
# compiler, its static analysis and its layout check (scripts/test.sh, scripts/lint.sh); libclang-rt-dev holds libFuzzer (scripts/fuzz.sh).
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q "${missing[@]}"
fi
