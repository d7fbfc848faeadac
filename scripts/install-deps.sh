#!/usr/bin/env bash
# Installs the Debian packages granpack needs (listed below).
# Idempotent: checks each package with dpkg-query and installs only what is
# missing. As root it runs apt-get; otherwise it prints the exact command.
set -euo pipefail

# CMake find_package names they provide: GTest, benchmark, OpenMP (g++),
# Eigen3, CHOLMOD (libsuitesparse-dev), LAPACK (liblapack-dev), Spectra
# (libspectra-dev, the Lanczos eigensolver of the vibrational modes), GSL, CLI11, tomlplusplus,
# nlohmann_json, fmt, HDF5, pybind11 (the Python module, python/granpack);
# Python: matplotlib, numpy, h5py, pytest (the Python package's tests);
# venv, pip, setuptools and wheel: `pip install .` into a virtual
# environment (docs/python.md "Installing");
# distributed (Dask) and mpi4py with OpenMPI: the sweeps' executors
# (granpack.sweep, docs/python.md "Sweeps on Dask or MPI"); lammps and
# OpenMPI's mpirun: the peer tests and `sound --engine lammps --mpi K`.
# libomp-dev: OpenMP for clang (the fuzz build's find_package(OpenMP)).
# libopenblas0-openmp: takes over libblas.so.3 / liblapack.so.3 (Debian
# alternatives), so CHOLMOD's supernodal factorisation runs on OpenBLAS
# instead of the reference BLAS (the linear response, docs/performance.md "Moduli").
packages=(
  cmake g++ make pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev
  libeigen3-dev libsuitesparse-dev liblapack-dev libspectra-dev libgsl-dev
  libopenblas0-openmp
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev
  libhdf5-dev hdf5-tools
  python3 python3-dev python3-matplotlib python3-numpy python3-h5py
  pybind11-dev python3-pytest
  python3-venv python3-pip python3-setuptools python3-wheel
  python3-distributed python3-mpi4py openmpi-bin
  lammps
  clang libclang-rt-14-dev libomp-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} Debian packages present."
  exit 0
fi

echo "install-deps: missing: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: not root. Run:"
  echo "  sudo apt-get update && sudo apt-get install -y --no-install-recommends ${missing[*]}"
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${missing[*]}"
